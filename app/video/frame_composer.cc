#include "app/video/frame_composer.h"

#include <algorithm>

namespace conchrc::app::video {

void CopyStateForRendering(const mjModel& model, const mjData& from, mjData* to) {
  std::copy_n(from.qpos, model.nq, to->qpos);
  std::copy_n(from.mocap_pos, 3 * model.nmocap, to->mocap_pos);
  std::copy_n(from.mocap_quat, 4 * model.nmocap, to->mocap_quat);
  to->time = from.time;
  mj_kinematics(&model, to);
  mj_comPos(&model, to);
  mj_camlight(&model, to);
  if (model.ntendon > 0) mj_tendon(&model, to);
}

FrameComposer::FrameComposer(const twin::RenderModel& model, const ResolvedVideo& video)
    : model_(*model.model),
      video_(video),
      scratch_(twin::MakeData(model_)),
      free_camera_(twin::DefaultFreeCamera(model_)) {
  // a buffer of the tile's size (the model's is the largest any view may need); resolving the
  // options checked the tile against the model's buffer
  renderer_ = std::make_unique<twin::OffscreenRenderer>(context_, model, video_.tile_width,
                                                        video_.tile_height, video_.quality);
  // Tiles alternate cameras every frame: the full images of every object shown stay resident
  // rather than being given back and uploaded again between two tiles of one frame.
  if (twin::TextureResidency* textures = renderer_->textures()) textures->set_budget(model_.ntex);
  frame_ = cv::Mat(video_.height, video_.width, CV_8UC3, cv::Scalar(0, 0, 0));
}

cv::Mat& FrameComposer::Compose(const mjData& data) {
  // the run's state into our own data, the kinematics recomputed there (see the header)
  mjData* d = scratch_.get();
  CopyStateForRendering(model_, data, d);

  if (!context_.IsCurrent()) context_.MakeCurrent();
  // pixels no tile covers (a width not divisible by the columns) would keep the last overlay
  if (video_.columns * video_.tile_width != video_.width ||
      video_.rows * video_.tile_height != video_.height ||
      static_cast<int>(video_.camera_ids.size()) != video_.columns * video_.rows) {
    frame_.setTo(cv::Scalar(0, 0, 0));
  }
  for (std::size_t i = 0; i < video_.camera_ids.size(); ++i) {
    const int column = static_cast<int>(i) % video_.columns;
    const int row = static_cast<int>(i) / video_.columns;
    // straight into the frame's tile: no image allocated or copied per frame
    cv::Mat tile = frame_(cv::Rect(column * video_.tile_width, row * video_.tile_height,
                                   video_.tile_width, video_.tile_height));
    if (video_.camera_ids[i] == kFreeCameraId) {
      renderer_->RenderInto(d, free_camera_, &tile);
    } else {
      renderer_->RenderInto(d, video_.camera_ids[i], &tile);
    }
  }
  return frame_;
}

}  // namespace conchrc::app::video
