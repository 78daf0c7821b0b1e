#pragma once
/*! \file estimator_params.hpp
 *  The estimator parameter file matching a simulated run: the site, the beacon layout and an
 *  INS prior (the truth at the start plus a seeded error of the scenario's prior sigmas). Only
 *  these keys are written; everything else stays at the estimator's defaults.
 */

#include <cstdint>
#include <string>

#include "beacon_landing/sim/scenario.hpp"
#include "beacon_landing/sim/trajectory.hpp"

namespace beacon_landing {
namespace sim {

/*! YAML with runway/azimuth_deg, runway/beacons ([x, y] list, dead beacons included: the
 *  estimator knows the layout, not the failures), magnetic_declination_deg,
 *  initial_pose/{x, y, z, yaw_deg} (yaw CCW from the runway x axis), initial_sigma/{xy, z,
 *  yaw_deg} and filter/initial_speed_mps (the airspeed; a
 *  recorded flight's speed at its start). */
std::string estimatorParametersYaml(const Scenario& scenario, const Trajectory& trajectory, std::uint64_t seed);

}  // namespace sim
}  // namespace beacon_landing
