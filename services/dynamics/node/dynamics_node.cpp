#include "dynamics_node.hpp"

#include <cmath>
#include <limits>

namespace edl::dyn {

DynamicsConfig ParseDynamicsConfig(const config::Node& root) {
  DynamicsConfig cfg;
  cfg.planet = ParsePlanet(root);
  const config::Node vehicle = root.Child("vehicle");
  int substeps = 10;
  if (auto integ = vehicle.OptionalChild("integrator")) {
    integ->OneOf("method", {"rk4"}, "rk4");
    substeps = static_cast<int>(integ->Integer("substeps", 10, 1, 10000));
    integ->Finish();
  }
  const auto infos = ListBodies(root);
  const auto nodes = vehicle.Sequence("bodies");
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const config::Node& b = nodes[i];
    BodyConfig bc;
    bc.id = infos[i].id;
    bc.name = infos[i].name;
    bc.mass = b.Number("mass_kg", config::kPositive);
    bc.model.planet = {cfg.planet.gm, cfg.planet.reference_radius, cfg.planet.rotation_rate};
    bc.model.substeps = substeps;
    bc.model.reference_area = b.Number("reference_area_m2", config::kPositive);
    const std::string table = b.File("cd_table");
    try {
      bc.model.cd_table = MachTable::FromCsvFile(table);
    } catch (const std::exception& e) {
      b.FailKey("cd_table", e.what());
    }
    for (const config::Node& p : b.OptionalSequence("parachutes")) {
      Parachute chute;
      chute.name = p.String("name");
      chute.cd = p.Number("cd", config::kPositive);
      const bool has_d = p.Has("diameter_m"), has_a = p.Has("area_m2");
      if (has_d == has_a) p.Fail("give exactly one of diameter_m or area_m2");
      if (has_d) {
        const double d = p.Number("diameter_m", config::kPositive);
        chute.area = kPi * d * d / 4.0;
      } else {
        chute.area = p.Number("area_m2", config::kPositive);
      }
      chute.inflation_time = p.Number("inflation_time_s", 0.0, config::kNonNegative);
      for (const auto& other : bc.model.parachutes) {
        if (other.name == chute.name) p.FailKey("name", "duplicate parachute name '" + chute.name + "'");
      }
      bc.model.parachutes.push_back(chute);
      p.Finish();
    }
    const config::Node s = b.Child("initial_state");
    bc.initial.radius = s.Number("radius_km", config::kPositive) * 1e3;
    if (bc.initial.radius <= cfg.planet.reference_radius * 0.5) s.FailKey("radius_km", "is inside the planet");
    bc.initial.lat = s.Number("lat_deg", {-90.0, 90.0}) * kDegToRad;
    bc.initial.lon = s.Number("lon_deg", {-360.0, 360.0}) * kDegToRad;
    bc.initial.speed = s.Number("speed_mps", config::kNonNegative);
    bc.initial.fpa = s.Number("fpa_deg", {-90.0, 90.0}) * kDegToRad;
    bc.initial.azimuth = s.Number("azimuth_deg", {-360.0, 360.0}) * kDegToRad;
    s.Finish();
    try {
      PointMassDynamics check(bc.model);
    } catch (const std::exception& e) {
      b.Fail(e.what());
    }
    b.Finish();
    cfg.bodies.push_back(std::move(bc));
  }
  vehicle.Finish();
  return cfg;
}

PointMassState InitialInertialState(const InitialState& s, double mass) {
  PointMassState st;
  // N and P coincide at t = 0, so the planet-fixed direction is the inertial one.
  st.p_N = FromSpherical(s.lat, s.lon, s.radius);
  const Mat3 R_NL = RotationPL(s.lat, s.lon);
  const Vec3 v_L(s.speed * std::cos(s.fpa) * std::cos(s.azimuth), s.speed * std::cos(s.fpa) * std::sin(s.azimuth),
                 -s.speed * std::sin(s.fpa));
  st.v_N = R_NL * v_L;
  st.mass = mass;
  return st;
}

void DynamicsNode::Configure(const config::Node& scenario, std::uint64_t /*seed*/) {
  config_ = ParseDynamicsConfig(scenario);
  for (const auto& bc : config_.bodies) {
    Body b;
    b.config = bc;
    b.model = std::make_unique<PointMassDynamics>(bc.model);
    b.state = InitialInertialState(bc.initial, bc.mass);
    b.deploy_time.assign(bc.model.parachutes.size(), std::numeric_limits<double>::quiet_NaN());
    bodies_.push_back(std::move(b));
  }
  state_writer_ = MakeWriter<msg::BodyState, msg::BodyStatePubSubType>(topics::kBodyState, qos::kStepWriter,
                                                                       SubscriberCount(topics::kBodyState));
  loads_writer_ = MakeWriter<msg::BodyLoads, msg::BodyLoadsPubSubType>(topics::kBodyLoads, qos::kStepWriter,
                                                                       SubscriberCount(topics::kBodyLoads));
  log().info("{} bodies, RK4 with {} sub-steps per step", bodies_.size(),
             config_.bodies.empty() ? 0 : config_.bodies.front().model.substeps);
}

msg::BodyState MakeBodyState(const PlanetParams& planet, const BodyConfig& body, const PointMassState& state,
                             std::uint64_t step, SimTimeNs t, const std::string& run_id) {
  const Kinematics kin = ComputeKinematics(state.p_N, state.v_N, ToSeconds(t), planet);
  msg::BodyState s;
  s.run_id(run_id);
  s.step(step);
  s.t_ns(t);
  s.body_id(body.id);
  s.body_name(body.name);
  s.active(true);
  for (int i = 0; i < 3; ++i) {
    s.p_NB_N()[i] = state.p_N[i];
    s.v_NB_N()[i] = state.v_N[i];
    s.p_PB_P()[i] = kin.p_P[i];
    s.v_PB_P()[i] = kin.v_P[i];
    s.w_NB_B()[i] = 0.0;
  }
  // 3-DOF: the body frame is not propagated; attitude reported as identity in N.
  const Quat q_PN(RotationNP(planet.rotation_rate * ToSeconds(t)).transpose());
  s.q_NB() = {1.0, 0.0, 0.0, 0.0};
  s.q_PB() = {q_PN.w(), q_PN.x(), q_PN.y(), q_PN.z()};
  s.mass(state.mass);
  s.lat_deg(kin.lat * kRadToDeg);
  s.lon_deg(kin.lon * kRadToDeg);
  s.alt(kin.alt);
  s.v_rel(kin.v_rel);
  s.fpa_deg(kin.fpa * kRadToDeg);
  s.azimuth_deg(kin.azimuth * kRadToDeg);
  // Flight condition unknown until the atmosphere at this state is evaluated.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  s.v_air(nan);
  s.mach(nan);
  s.qbar(nan);
  s.a_sensed_N() = {nan, nan, nan};
  s.accel_g(nan);
  return s;
}

std::vector<msg::BodyState> InitialBodyStates(const DynamicsConfig& config, const std::string& run_id) {
  std::vector<msg::BodyState> out;
  for (const auto& b : config.bodies) {
    out.push_back(MakeBodyState(config.planet, b, InitialInertialState(b.initial, b.mass), 0, 0, run_id));
  }
  return out;
}


bool DynamicsNode::Step(std::uint64_t k, SimTimeNs t, SimTimeNs dt) {
  const double ts = ToSeconds(t);
  for (const msg::Command& c : Commands()) {
    if (c.kind() == msg::CMD_DEPLOY) {
      bool found = false;
      for (auto& b : bodies_) {
        for (std::size_t i = 0; i < b.config.model.parachutes.size(); ++i) {
          if (b.config.model.parachutes[i].name == c.target_name() && std::isnan(b.deploy_time[i])) {
            b.deploy_time[i] = ts;
            found = true;
            PublishEvent(k, t, "parachute_deploy", b.config.name + "/" + c.target_name());
            log().info("parachute {} deployed on {}", c.target_name(), b.config.name);
          }
        }
      }
      if (!found) throw std::runtime_error("deploy command for unknown or already deployed parachute '" + c.target_name() + "'");
    } else {
      throw std::runtime_error("dynamics cannot execute command kind " + std::to_string(static_cast<int>(c.kind())));
    }
  }
  // The atmosphere of step k comes with the environment's acknowledgement.
  const auto& samples = UpstreamAck().atmosphere();
  effort_ = {0, 0};
  for (auto& b : bodies_) {
    const msg::AtmosphereSample* a = nullptr;
    for (const auto& s : samples) {
      if (s.body_id() == b.config.id) a = &s;
    }
    if (a == nullptr) throw std::runtime_error("no atmosphere sample for body " + b.config.name);
    StepInputs in;
    in.atmosphere.alt0 = a->alt();
    in.atmosphere.density = a->density();
    in.atmosphere.ddensity_dalt = a->ddensity_dalt();
    in.atmosphere.speed_of_sound = a->speed_of_sound();
    in.atmosphere.dspeed_of_sound_dalt = a->dspeed_of_sound_dalt();
    in.atmosphere.wind_N = Vec3(a->wind_N()[0], a->wind_N()[1], a->wind_N()[2]);
    in.parachute_deploy_time = b.deploy_time;
    const auto loads = b.model->EvaluateLoads(b.state, ts, in);
    msg::BodyLoads l;
    l.run_id(run_id());
    l.step(k);
    l.t_ns(t);
    l.body_id(b.config.id);
    for (int i = 0; i < 3; ++i) {
      l.f_aero_N()[i] = loads.f_aero_N[i];
      l.f_thrust_N()[i] = 0.0;
      l.a_sensed_N()[i] = loads.a_sensed_N[i];
    }
    l.accel_g(loads.a_sensed_N.norm() / kStandardGravity);
    l.cd(loads.cd);
    l.drag_area(loads.drag_area);
    l.mass_flow(0.0);
    loads_writer_->Write(l);
    Ack().loads().push_back(l);
    // The complete BodyState(k): kinematics with the flight condition at t_k.
    msg::BodyState full = MakeBodyState(config_.planet, b.config, b.state, k, t, run_id());
    const Vec3 v_air(a->v_air_N()[0], a->v_air_N()[1], a->v_air_N()[2]);
    full.v_air(v_air.norm());
    full.mach(a->mach());
    full.qbar(a->qbar());
    for (int i = 0; i < 3; ++i) full.a_sensed_N()[i] = loads.a_sensed_N[i];
    full.accel_g(l.accel_g());
    state_writer_->Write(full);
    PointMassDynamics::Effort e{0, 0};
    b.state = b.model->Step(b.state, ts, ToSeconds(dt), in, &e);
    if (!b.state.p_N.allFinite() || !b.state.v_N.allFinite()) {
      throw std::runtime_error("state of body " + b.config.name + " is not finite after step " + std::to_string(k));
    }
    effort_.rhs_evals += e.rhs_evals;
    effort_.substeps += e.substeps;
    // The kinematics of step k+1, for Tick(k+1).
    Ack().states().push_back(MakeBodyState(config_.planet, b.config, b.state, k + 1, t + dt, run_id()));
  }
  return false;
}

}  // namespace edl::dyn
