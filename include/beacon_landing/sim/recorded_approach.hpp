#pragma once
/*! \file recorded_approach.hpp
 *  Replays a recorded landing (data/real_landings/pseq*_final_approach.csv: EKF NED positions,
 *  aviation FRD/NED attitude, see its README) as a runway-frame trajectory: the touchdown point
 *  becomes the runway origin and the final-approach course the runway x axis.
 */

#include <string>

#include "beacon_landing/sim/scenario.hpp"
#include "beacon_landing/sim/trajectory.hpp"

namespace beacon_landing {
namespace sim {

/*! Reads approach/recorded_csv from approach/recorded_start_s on. Time 0 of the trajectory is
 *  the first replayed row. Touchdown is the first row within 1 m of the lowest EKF height of
 *  the file (the EKF drifts by about a metre near the ground); the course is that of the last
 *  10 s before it. After touchdown base_link stays at approach/ground_height_m. Returns false with
 *  a message for an unreadable file, missing columns or a landing it cannot find. */
bool loadRecordedApproach(const Scenario& scenario, Trajectory* trajectory, std::string* error);

}  // namespace sim
}  // namespace beacon_landing
