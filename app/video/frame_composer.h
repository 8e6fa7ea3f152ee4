// One video frame of a run: the chosen cameras rendered off-screen and tiled, from a private copy
// of the run's state, so recording never touches the run's mjData.
//
// Compose() copies the state (qpos, mocap poses, time) into the composer's own mjData and
// recomputes the kinematics there (mj_kinematics, mj_comPos, mj_camlight, mj_tendon): the frame
// shows the bodies at exactly data.time. (The run's own data holds, after mj_step, kinematics of
// the state before the step's integration: one step behind.) Each camera is rendered at the tile
// size into a grid of columns x rows, filling the frame row by row; tiles left over are black.
//
// Threads: owns an EglContext; construct, compose and destroy on one thread. It makes its context
// current before rendering (the run's inspection renderer has its own and does the same).
#ifndef CONCHRC_APP_VIDEO_FRAME_COMPOSER_H_
#define CONCHRC_APP_VIDEO_FRAME_COMPOSER_H_

#include <mujoco/mujoco.h>

#include <memory>
#include <opencv2/core.hpp>

#include "app/video/video_options.h"
#include "twin/egl_context.h"
#include "twin/mujoco_handles.h"
#include "twin/offscreen_renderer.h"

namespace conchrc::app::video {

// Copies the state of `from` a renderer needs (qpos, mocap poses, time) into `to` (data of the
// same model) and computes its kinematics there: bodies, geoms, sites, cameras, lights, tendons.
void CopyStateForRendering(const mjModel& model, const mjData& from, mjData* to);

class FrameComposer {
 public:
  // `model` (the run's, outliving this; with the source of its full texture images when it
  // holds stand-ins: twin/render_model.h) and `video` resolved against it (ResolveVideoOptions).
  // Throws twin::EglError when no OpenGL context can be made.
  FrameComposer(const twin::RenderModel& model, const ResolvedVideo& video);
  FrameComposer(const FrameComposer&) = delete;
  FrameComposer& operator=(const FrameComposer&) = delete;

  // The frame (CV_8UC3 BGR, video.width x video.height, upright) of `data`'s state. `data` is
  // read only. The returned image is reused by the next call.
  cv::Mat& Compose(const mjData& data);

  // The renderer's description of the OpenGL context, for logs.
  const std::string& renderer_description() const { return context_.description(); }

 private:
  const mjModel& model_;
  ResolvedVideo video_;
  twin::EglContext context_;
  twin::MjDataPtr scratch_;
  twin::FreeCamera free_camera_;  // for kFreeCameraId
  std::unique_ptr<twin::OffscreenRenderer> renderer_;
  cv::Mat frame_;
};

}  // namespace conchrc::app::video

#endif  // CONCHRC_APP_VIDEO_FRAME_COMPOSER_H_
