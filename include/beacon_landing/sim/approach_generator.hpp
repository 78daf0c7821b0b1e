#pragma once
/*! \file approach_generator.hpp
 *  The synthetic fixed-wing final approach: a glide slope flown by a simple guidance law that
 *  corrects initial offsets (banking into its turns), crabbing into a crosswind (optionally
 *  decrabbing before touchdown), smooth seeded turbulence, an exponential flare, touchdown and a
 *  rollout that decelerates to a stop.
 */

#include <cstdint>

#include "beacon_landing/sim/scenario.hpp"
#include "beacon_landing/sim/trajectory.hpp"

namespace beacon_landing {
namespace sim {

/*! Flies the scenario's approach from t = 0, sampled every 10 ms. The wheels touch the runway
 *  at the runway origin (up to turbulence); the trajectory ends stop_hold_s after the stop. */
Trajectory generateApproach(const Scenario& scenario, std::uint64_t seed);

}  // namespace sim
}  // namespace beacon_landing
