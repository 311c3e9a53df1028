// Scenario parsing for aerodynamics models (keys documented in
// services/dynamics/README.md, "Aerodynamics").
//
//   aero:
//     model: constant_cd | mach_table | linear | table | sphere_cone | parachute | damping | sum
//     reference: {area_m2: .., length_m: .., mrp_m: [x, y, z], q_BR: [w, x, y, z]}   # optional
//     scale: ..   # optional, > 0 (default 1): every force and moment coefficient times scale (ScaledAero)
//     ... model keys ...
//
// Every key is validated; unknown keys are rejected (config::Node::Finish).
// Bad values throw config::ConfigError naming file:line:col and key.
#pragma once

#include <memory>

#include "edl/aero/aero.hpp"
#include "edl/aero/models.hpp"
#include "edl/config.hpp"

namespace edl::aero {

// Builds the model described by `aero_node` (a map). CSV paths are resolved
// against the directory of the YAML file that names them.
std::unique_ptr<AeroModel> ParseAeroModel(const config::Node& aero_node);

// The `reference` sub-map (absent: area 1 m^2, length 1 m, MRP at the body
// reference point, R = B). Throws config::ConfigError.
AeroReference ParseAeroReference(const config::Node& parent);

// Load-time check the dynamics node calls per body: throws
// config::ConfigError at `where` ("<body>: has an aerodynamics model (<name>)
// but the scenario has no atmosphere") if the model needs an atmosphere and
// none is configured.
void RequireAtmosphere(const AeroModel& model, bool have_atmosphere, const config::Node& where);

}  // namespace edl::aero
