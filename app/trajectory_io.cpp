#include "app/trajectory_io.h"

#include "core/record/trajectory_files.h"

namespace parallax::app {

void writeGroundTruthTum(const std::vector<sim::GroundTruthSample>& samples, const std::filesystem::path& path) {
  std::vector<eval::StampedPose> poses;
  poses.reserve(samples.size());
  for (const auto& s : samples) poses.push_back({toSeconds(s.stamp), s.T_W_B});
  record::writePoseTum(poses, path, "ground truth body pose");
}

}  // namespace parallax::app
