#include "core/record/mission_outputs.h"

#include <fstream>

#include "core/record/output_files.h"
#include "core/record/trajectory_files.h"
#include "core/common/errors.h"

namespace parallax::record {

namespace {

void writeVioTrace(const std::vector<perception::VioFrameTrace>& trace, const std::filesystem::path& path) {
  std::ofstream f(path);
  if (!f) throw FileError(path.string() + ": cannot write file");
  f << "sequence,stamp_s,predicted_x,predicted_y,predicted_z,refined_x,refined_y,refined_z,x,y,z,yaw_rad,"
       "tracks,visible,keyframe,rejected,window_shift_m,landmarks,relocated,loop_shift_m\n";
  f.precision(9);
  for (const auto& r : trace) {
    f << r.sequence << ',' << r.stamp_s;
    for (const Vec3* v : {&r.predicted, &r.refined, &r.estimate}) f << ',' << v->x() << ',' << v->y() << ',' << v->z();
    f << ',' << r.yaw_rad << ',' << r.tracks << ',' << r.visible << ',' << int(r.keyframe) << ',' << int(r.rejected) << ','
      << r.window_shift_m << ',' << r.landmarks << ',' << r.relocated << ',' << r.loop_shift_m << '\n';
  }
  f.close();
  if (!f) throw FileError(path.string() + ": write failed (disk full?)");
}

void writeMapAnchorTrace(const std::vector<perception::MapAnchorRecord>& trace, const std::filesystem::path& path) {
  std::ofstream f(path);
  if (!f) throw FileError(path.string() + ": cannot write file");
  f << "stamp_s,points,matches,applied,fit_x,fit_y,offset_x,offset_y,sigma_m\n";
  f.precision(9);
  for (const auto& r : trace) {
    f << r.stamp_s << ',' << r.points << ',' << r.matches << ',' << int(r.applied) << ',' << r.fit.x() << ',' << r.fit.y()
      << ',' << r.offset.x() << ',' << r.offset.y() << ',' << r.sigma_m << '\n';
  }
  f.close();
  if (!f) throw FileError(path.string() + ": write failed (disk full?)");
}

}  // namespace

std::string droneSuffix(int uav) { return uav == 0 ? std::string() : "_uav" + std::to_string(uav); }

void writeMissionRecords(const mission::Mission& mission, const std::vector<OdometryTraces>& traces,
                         const std::filesystem::path& dir) {
  for (int k = 0; k < mission.uavs(); ++k) {
    const std::string suffix = droneSuffix(k);
    const mission::AgentRecord& record = mission.agent(k).record();
    writeAtomically(dir / ("estimate" + suffix + ".tum"), [&](const auto& p) { writeEstimateTum(record.estimated, p); });
    writeAtomically(dir / ("planning" + suffix + ".csv"), [&](const auto& p) { writePlanningSteps(record.planning, p); });
    if (static_cast<std::size_t>(k) >= traces.size()) continue;
    if (const auto* vio = traces[static_cast<std::size_t>(k)].vio; vio && !vio->trace().empty()) {
      writeAtomically(dir / ("vio_trace" + suffix + ".csv"), [&](const auto& p) { writeVioTrace(vio->trace(), p); });
    }
    if (const auto* anchor = traces[static_cast<std::size_t>(k)].anchor; anchor && !anchor->trace().empty()) {
      writeAtomically(dir / ("map_anchor" + suffix + ".csv"), [&](const auto& p) { writeMapAnchorTrace(anchor->trace(), p); });
    }
  }
  writeAtomically(dir / "map.bt", [&](const auto& p) { mission.map().map().tree().saveBinary(p); });
  writeAtomically(dir / "map.ply", [&](const auto& p) { map::saveOccupiedPly(mission.map().map(), p); });
  writeText(dir / "log.txt", [&](std::ostream& f) {
    for (const auto& line : mission.mergedLog()) f << line << '\n';
  });
}

}  // namespace parallax::record
