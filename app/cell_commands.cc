#include "app/cell_commands.h"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/cell_options.h"
#include "app/cli_checks.h"
#include "app/video/codec_module.h"
#include "perception/output_file.h"
#include "twin/cell.h"
#include "twin/egl_context.h"
#include "twin/offscreen_renderer.h"
#include "twin/physics_loop.h"

namespace conchrc::app {
namespace {

struct ModelOptions {
  CellOptions cell;
  std::string export_dir;
};

void RunModel(const ModelOptions& options) {
  const twin::Cell cell = twin::Cell::Build(ResolveCellConfig(options.cell));
  const mjModel& m = cell.model();
  std::cout << "cell: " << cell.config().source << "\n"
            << "bodies " << m.nbody << ", joints " << m.njnt << ", dofs " << m.nv << ", actuators "
            << m.nu << ", geoms " << m.ngeom << ", cameras " << m.ncam << ", sensors " << m.nsensor
            << ", objects " << cell.objects().size() << ", model hash " << cell.ModelHash() << "\n";
  for (const twin::CellRobot& robot : cell.robots()) {
    std::cout << "robot " << robot.name << ": " << robot.joints.size() << " joints\n";
  }
  for (const twin::CellObject& object : cell.objects()) {
    std::cout << object.name << " " << perception::Payload(object.label) << " at ("
              << object.home_position.x() << ", " << object.home_position.y() << ")\n";
  }
  if (!options.export_dir.empty()) {
    cell.Export(options.export_dir);
    std::cout << "exported " << options.export_dir << "/cell.xml and " << 6 * cell.objects().size()
              << " textures\n";
  }
}

// [s] the longest settle before a render: an hour of simulated time (minutes of wall time)
constexpr double kMaxSettle = 3600.0;

struct RenderOptions {
  CellOptions cell;
  std::string camera;
  std::string out;
  int width = 0;  // 0: the camera's configured size
  int height = 0;
  double settle = 0.0;  // simulated seconds to step before rendering
};

void RunRender(const RenderOptions& options) {
  const twin::Cell cell = twin::Cell::Build(ResolveCellConfig(options.cell));
  // Validate everything before touching the output path: nothing is half-written.
  const std::string extension = std::filesystem::path(options.out).extension().string();
  if (extension != ".png" && extension != ".jpg" && extension != ".ppm") {
    throw std::invalid_argument("--out " + options.out + ": expected a .png, .jpg or .ppm file");
  }
  int width = options.width, height = options.height;
  for (const twin::CameraConfig& camera : cell.config().cameras) {
    if (camera.name == options.camera) {
      if (width == 0) width = camera.width;
      if (height == 0) height = camera.height;
    }
  }
  if (width == 0) width = 800;  // Baxter's simulated cameras are 800 x 800 (robot-facts.md)
  if (height == 0) height = 800;
  // the output path is checked before any work (a missing or read-only folder, a device)
  perception::ResolveOutputPath(options.out, /*create_folders=*/true);
  twin::PhysicsLoop loop(cell);
  if (options.settle > 0 && !loop.StepFor(options.settle)) {
    throw std::runtime_error("MuJoCo warning while settling: " + loop.warnings());
  }
  twin::EglContext context;
  twin::OffscreenRenderer renderer(context, loop.cell().render_model());
  const twin::Frame frame = renderer.Render(loop.data(), options.camera, width, height);
  // encoded in memory, then written all or nothing with every write checked (a full disk)
  // OpenCV's imgcodecs, in the codec module (app/video/codec_module.h: why)
  const std::vector<unsigned char> encoded =
      app::video::LoadCodecs().encode_image(extension, frame.bgr);
  perception::WriteFileAtomically(
      options.out, std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()),
      /*create_folders=*/true);
  std::cout << "wrote " << options.out << " (" << width << "x" << height << ", camera "
            << options.camera << ", renderer " << context.gl_renderer() << ")\n";
}

}  // namespace

void RegisterModelCommand(CLI::App& app) {
  auto options = std::make_shared<ModelOptions>();
  CLI::App* command = app.add_subcommand(
      "model", "assemble the cell from its description and URDFs; print a summary");
  AddCellOptions(command, &options->cell);
  command->add_option("--export", options->export_dir,
                      "write the assembled MJCF (cell.xml) and its textures into DIR, loadable "
                      "by MuJoCo's own tools");
  command->callback([options] { RunModel(*options); });
}

void RegisterRenderCommand(CLI::App& app) {
  auto options = std::make_shared<RenderOptions>();
  CLI::App* command =
      app.add_subcommand("render", "render one camera of the cell off-screen (headless EGL)");
  AddCellOptions(command, &options->cell);
  command->add_option("--camera", options->camera, "camera name")->required();
  command->add_option("--out", options->out, "output image (.png, .jpg, .ppm)")->required();
  command->add_option("--width", options->width, "width in pixels (default: the camera's)")
      ->check(FiniteNumberIn(1, 8192));
  command->add_option("--height", options->height, "height in pixels (default: the camera's)")
      ->check(FiniteNumberIn(1, 8192));
  command
      ->add_option("--settle", options->settle,
                   "simulated seconds to step from the home pose before rendering (at most 3600)")
      ->check(NonNegativeNumber());
  command->callback([options] {
    // NaN passes CLI11's range checks; an unbounded settle never returns (issue 20)
    if (!(options->settle >= 0.0 && options->settle <= kMaxSettle)) {
      std::ostringstream message;
      message << "--settle " << options->settle << ": expected simulated seconds from 0 to "
              << kMaxSettle;
      throw std::invalid_argument(message.str());
    }
    RunRender(*options);
  });
}

}  // namespace conchrc::app
