// The master's workspace (docs/CONVENTIONS.md, "Workspace") and seeded samples of it.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "src/master/master_geometry.h"

namespace spmtwin::kin {

// Tilt angle(Z_E, Z) up to max_tilt in every azimuth, torsion within +-max_torsion (rad).
struct Workspace {
  double max_tilt = 30.0 * kDegToRad;
  double max_torsion = 50.0 * kDegToRad;
};

// `count` seeded random orientations spread over the workspace: azimuth uniform, tilt
// uniform over the spherical cap (cos(tilt) uniform), torsion uniform. Same seed, same
// poses, on every platform (std::mt19937 with our own uniform mapping).
std::vector<Eigen::Matrix3d> SampleWorkspace(int count, std::uint32_t seed,
                                             const Workspace& workspace = {});

// The workspace's edges: the tilt limit at 36 azimuths, each with torsion -max, 0, +max;
// torsion +-max at zero tilt; and the home pose (last).
std::vector<Eigen::Matrix3d> WorkspaceEdgePoses(const Workspace& workspace = {});

}  // namespace spmtwin::kin

namespace spmtwin::kin {

// A smooth seeded path inside the workspace, sampled every `dt` seconds: the tilt
// azimuth turns, the tilt and torsion swing between their limits (98 % of them) on
// incommensurate periods of a few seconds. Angular speeds stay below ~1.5 rad/s.
std::vector<Eigen::Matrix3d> SmoothWorkspacePath(int count, double dt, std::uint32_t seed,
                                                 const Workspace& workspace = {});

}  // namespace spmtwin::kin
