// parallax render: one RGB and depth image of a scene from a given pose.

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>

#include "app/app_config.h"
#include "app/app_context.h"
#include "core/record/image_io.h"
#include "core/common/errors.h"
#include "drivers/sim/renderer.h"

namespace parallax::app {

void addRenderCommand(CLI::App& app) {
  struct Options {
    std::string scene = "industrial";
    std::string pose;
    std::string out;
    ConfigOptions config;
  };
  auto opts = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("render", "Render the camera view of a scene from one pose");
  cmd->add_option("--scene", opts->scene, "Built-in scene name or scene YAML path")
      ->capture_default_str();
  cmd->add_option("--pose", opts->pose, "Body pose X,Y,Z,YAW (metres, radians)")->required();
  cmd->add_option("--out", opts->out, "Output folder")->required();
  opts->config.addTo(*cmd);
  cmd->callback([opts] {
    const auto [position, yaw] = parsePose(opts->pose, "--pose");
    const AppConfig config = readParams<AppConfig>(opts->config.load());
    const sim::Scene scene = sim::loadScene(sim::resolveScenePath(opts->scene, resourceDir()));
    const sim::EmbreeRenderer renderer(scene, config.sim.render);
    const auto K = config.sim.camera.intrinsics();
    const double pitch = config.sim.camera.gimbal_pitch_down_deg * std::acos(-1.0) / 180.0;
    const Pose T_W_C = cameraPoseFromBody(position, yaw, pitch);
    RgbImage rgb;
    DepthImage depth;
    renderer.render(T_W_C, K, &rgb, &depth, config.sim.seed);
    const std::filesystem::path out(opts->out);
    makeOutputDir(out);
    record::writeRgbPng(rgb, out / "rgb.png");
    record::writeDepthPngMillimetres(depth, out / "depth.png");
    record::writeDepthFloat(depth, out / "depth.tiff");
    std::printf("rendered %s from (%.2f, %.2f, %.2f, yaw %.2f): %dx%d, fx = %.1f px -> %s\n",
                scene.name.c_str(), position.x(), position.y(), position.z(), yaw, K.width,
                K.height, K.fx, out.string().c_str());
  });
}

}  // namespace parallax::app
