// Run summary figures and the atomic JSON writer.
#include "core/run/run_summary.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "core/base/errors.hpp"
#include "core/bodies/propeller.hpp"
#include "core/bodies/reach.hpp"
#include "core/ice/boundary.hpp"
#include "core/physics/integrator.hpp"
#include "core/physics/pmb_forces.hpp"
#include "core/run/stepping_plan.hpp"

namespace propice {

nlohmann::json loadStatistics(const State& state, std::size_t body, double from_s) {
  std::vector<LoadSample> window;
  for (const LoadSample& s : state.loads.history()) {
    if (s.time_s >= from_s) window.push_back(s);
  }
  const std::vector<LoadSample>& history = window;
  const char* names[] = {"Fx_N", "Fy_N", "Fz_N", "Mx_Nm", "My_Nm", "Mz_Nm"};
  nlohmann::json out = nlohmann::json::object();
  for (int c = 0; c < 6; ++c) {
    double sum = 0, peak = 0;
    for (const LoadSample& s : history) {
      if (body >= s.bodies.size()) continue;
      const Wrench& w = s.bodies[body].total;
      const double v = c < 3 ? w.force[c] : w.moment[c - 3];
      sum += v;
      if (std::abs(v) > std::abs(peak)) peak = v;
    }
    const double mean = history.empty() ? 0 : sum / static_cast<double>(history.size());
    out[names[c]] = {{"mean", mean}, {"peak", peak}};
  }
  out["samples"] = history.size();
  return out;
}

EnergyBalance energyBalance(const State& state, const EnergyTerms& now) {
  EnergyBalance b;
  b.input = state.ledger.input();
  b.gained = now.total() - state.initialStoredEnergy;
  b.dissipated = state.ledger.dissipated();
  const double residual = b.input - b.gained - b.dissipated;
  b.relativeResidual = b.input != 0 ? std::abs(residual / b.input) : std::abs(residual);
  return b;
}

double bodyWorkFromLoads(const Model& model, const State& state) {
  double work = 0, previous = 0;
  for (const LoadSample& s : state.loads.history()) {
    const double interval = s.time_s - previous;
    previous = s.time_s;
    for (std::size_t b = 0; b < model.bodies.size() && b < s.bodies.size(); ++b) {
      const RigidBody& body = model.bodies[b];
      const Wrench& w = s.bodies[b].total;
      work -= interval * (w.moment.dot(body.angularVelocity()) + w.force.dot(body.spec.velocity));
    }
  }
  return work;
}

nlohmann::json energyBalanceJson(const Model& model, const State& state) {
  const EnergyTerms now = energy(model, state);
  const EnergyBalance b = energyBalance(state, now);
  const EnergyLedger& l = state.ledger;
  nlohmann::json j;
  j["input"] = {{"body_contact_impulses", l.bodyWork},
                {"contact_placement", l.placementWork},
                {"supports", l.supportWork},
                {"total", b.input}};
  j["bodies_work_from_loads"] = bodyWorkFromLoads(model, state);
  j["gained"] = {{"total", b.gained}};
  j["gained"]["stored_now"] = {
      {"kinetic", now.kinetic}, {"elastic", now.elastic}, {"short_range", now.shortRange}};
  j["gained"]["stored_at_start"] = state.initialStoredEnergy;
  j["dissipated"] = {{"fracture", l.fracture},
                     {"contact", l.contactLoss},
                     {"absorbing_layers", l.layerLoss},
                     {"crushed_ice", l.granularLoss},
                     {"crushing", l.crushing},
                     {"softening", l.softening},
                     {"panel_crushing", l.panelCrushing},
                     {"total", b.dissipated}};
  j["residual"] = b.input - b.gained - b.dissipated;
  j["relative_residual"] = b.relativeResidual;
  return j;
}

DamageBeyondCut damageBeyondCut(const Model& model, const State& state, double horizons) {
  DamageBeyondCut out;
  if (model.bodies.empty() || !(state.time > 0)) return out;
  const double horizon = model.material.horizon;
  // classifyReach calls Free what lies within (margin - one horizon) of the reach.
  const std::vector<ReachClass> reach =
      classifyReach(model.reference, model.bodies, rigidVelocity(model.scene), state.time,
                    (horizons + 1) * horizon, horizon);
  const BondList& bonds = model.bonds;
  for (std::size_t i = 0; i < model.particleCount(); ++i) {
    if (reach[i] == ReachClass::Free) continue;
    for (std::uint32_t b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b) {
      if (reach[bonds.partner[b]] == ReachClass::Free) continue;
      ++out.bonds;
      out.broken += state.broken[b];
    }
  }
  return out;
}

double momentumResidual(const Model& model, const State& state) {
  const Vec3 change = iceMomentum(model, state) - state.initialMomentum;
  const Vec3 external = state.contactImpulseOnIce + state.supportImpulseOnIce;
  const double scale = state.contactImpulseOnIce.norm() + state.supportImpulseOnIce.norm();
  if (scale == 0) return (change - external).norm();
  return (change - external).norm() / scale;
}

nlohmann::json modelFigures(const Model& model, int threads, const nlohmann::json& stepping) {
  nlohmann::json j;
  j["scene"] = model.scene.name;
  j["particles"] = model.particleCount();
  j["full_block_particles"] = model.fullBlockParticles;
  j["extent"] = model.scene.ice.autoExtent ? "auto" : "block";
  // What the lattice covers at t = 0 (with extent = "auto", the part of the block kept).
  if (!model.reference.empty()) {
    Vec3 lo = model.reference.front(), hi = lo;
    for (const Vec3& p : model.reference) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    j["lattice_min_m"] = {lo.x(), lo.y(), lo.z()};
    j["lattice_max_m"] = {hi.x(), hi.y(), hi.z()};
  }
  j["bonds"] = model.bonds.size();
  j["precision"] = model.scene.precision == Precision::Float ? "float" : "double";
  j["bonds_per_particle"] =
      2.0 * model.bonds.size() / std::max<std::size_t>(1, model.particleCount());
  std::string whyNot;
  if (model.bondLayout == BondLayout::Rows) {
    j["bond_loop"] = requestedBondLayout() == BondLayout::Rows
                         ? "partner-list rows (as asked: --layout rows)"
                         : "partner-list rows (the faster layout here, see stepping.why)";
  } else {
    j["bond_loop"] = usesLatticeStencil(model, &whyNot) ? std::string("lattice stencil")
                                                        : "partner-list rows (" + whyNot + ")";
  }
  // The instruction set of the bond passes, and the ones this CPU could have run.
  j["simd"] = simdTargetName(model.simd);
  j["simd_runnable"] = runnableSimdTargetList();
  j["held_particles"] = model.heldIndex.size();
  std::size_t absorbing = 0;
  for (float r : model.absorbRate) absorbing += r > 0;
  j["absorbing_particles"] = absorbing;
  if (model.scene.ice.autoExtent) {
    j["auto_removed_faces"] = model.removedFaces;
    j["auto_removed_reflecting_faces"] = removedReflectingFaces(model);
  }
  j["dx_m"] = model.material.dx;
  j["horizon_m"] = model.material.horizon;
  j["micromodulus_N_per_m6"] = model.material.micromodulus;
  j["critical_stretch"] = model.material.criticalStretch;
  j["fracture_energy_J_per_m2"] = model.material.fractureEnergy;
  // The bond law in tension: brittle, or a softening tail to s_f = ratio x s0.
  j["bond_law"] = model.material.softens() ? "softening" : "brittle";
  j["softening_ratio"] = model.material.softens() ? model.material.softeningRatio : 1.0;
  j["bulk_modulus_Pa"] = model.material.bulkModulus;
  // k / dx: how stiff the short-range repulsion makes a medium of grains dx apart (Silling's
  // k falls as m^-5 at a fixed horizon; ice.short_range_modulus fixes it).
  j["short_range_medium_modulus_Pa"] = pmbShortRangeStiffness(model.material) / model.material.dx;
  j["dt_bound_with_short_range_s"] = stableTimeStepWithRepulsion(model);
  j["dt_bound_s"] = model.time.stableBound;
  j["dt_s"] = model.time.dt;
  j["steps"] = model.time.steps;
  j["simulated_time_s"] = model.time.dt * static_cast<double>(model.time.steps);
  j["bond_updates"] =
      static_cast<double>(model.bonds.size()) * static_cast<double>(model.time.steps);
  j["threads"] = threads;
  if (stepping.is_object()) {
    j["estimated_wall_time_s"] = stepping.value("estimated_wall_time_s", 0.0);
    j["stepping"] = stepping;
  }
  nlohmann::json bodies = nlohmann::json::array();
  for (const RigidBody& b : model.bodies) {
    nlohmann::json jb;
    jb["name"] = b.spec.name;
    jb["panels"] = b.mesh.panelCount();
    jb["groups"] = b.mesh.groupNames;
    jb["bounding_radius_m"] = b.boundingRadius;
    jb["rotation_rate_rev_per_s"] = b.spec.rotationRate;
    // The contact law, so that a run's outputs say which one its loads come from.
    jb["contact"] = b.spec.indenterStiffness  ? "LAMMPS indenter"
                    : b.spec.crushingPressure ? "crushing at the panels"
                                              : "momentum exchange";
    if (b.spec.crushingPressure) jb["crushing_pressure_Pa"] = *b.spec.crushingPressure;
    if (b.spec.shape == BodyShape::Propeller) {
      const PropellerGeometry g = loadPropellerGeometry(b.spec.geometryFile);
      const PropellerFigures f =
          propellerFigures(g, b.mesh, b.spec.radialPanels, b.spec.chordwisePanels);
      jb["geometry"] = g.name;
      jb["blades"] = g.blades;
      jb["diameter_m"] = g.diameter;
      jb["panels_per_blade"] = f.panelsPerBlade;
      jb["hub_panels"] = f.hubPanels;
      jb["blade_surface_area_m2"] = f.bladeSurfaceArea;
      jb["expanded_area_ratio"] = f.expandedAreaRatio;
      jb["expanded_area_ratio_table"] = f.expandedAreaRatioTable;
      jb["blade_volume_m3"] = f.bladeVolume;
      jb["tip_speed_m_per_s"] = std::numbers::pi * g.diameter * std::abs(b.spec.rotationRate);
    } else {
      jb["volume_m3"] = b.mesh.enclosedVolume();
    }
    bodies.push_back(jb);
  }
  j["bodies"] = bodies;
  return j;
}

nlohmann::json runSummary(const Model& model, const State& state, const RunTiming& timing) {
  nlohmann::json j = modelFigures(model, timing.threads, timing.stepping);
  j["scene_as_run"] = model.scene.tomlText;
  j["scene_file"] = model.scene.sourcePath;
  j["complete"] = timing.complete;
  if (!timing.note.empty()) j["note"] = timing.note;
  j["steps_done"] = state.step;
  j["time_reached_s"] = state.time;
  j["wall_time_s"] = timing.wall_s;
  const double updates = static_cast<double>(model.bonds.size()) * static_cast<double>(state.step);
  j["bond_updates_per_second"] = timing.wall_s > 0 ? updates / timing.wall_s : 0;
  j["broken_bond_fraction"] =
      model.bonds.size() ? static_cast<double>(state.brokenBonds) / model.bonds.size() : 0;
  double maxDamage = 0;
  for (std::size_t i = 0; i < model.particleCount(); ++i) {
    maxDamage = std::max(maxDamage, state.damage(model, i));
  }
  j["max_damage"] = maxDamage;
  j["contact_events"] = state.contactEvents;
  {
    // Active region: fraction of rows evaluated, per load sample (at most ~200 kept here).
    nlohmann::json a;
    const IceSpec& ice = model.scene.ice;
    a["enabled"] = ice.activeRegion && ice.activeTolerance > 0;
    a["tolerance_m"] = ice.activeTolerance;
    a["final_fraction"] = state.activeFraction;
    double sum = 0;
    for (const auto& sample : state.activeHistory) sum += sample.second;
    const std::size_t count = state.activeHistory.size();
    a["mean_fraction"] = count ? sum / static_cast<double>(count) : state.activeFraction;
    nlohmann::json history = nlohmann::json::array();
    const std::size_t stride = std::max<std::size_t>(1, (count + 199) / 200);
    for (std::size_t k = 0; k < count; k += stride) {
      history.push_back({state.activeHistory[k].first, state.activeHistory[k].second});
    }
    a["history_t_fraction"] = history;
    j["active_region"] = a;
  }
  j["momentum_balance_residual"] = momentumResidual(model, state);
  if (hasCrushingBody(model)) j["crushed_through_particles"] = state.crushedThrough;
  const EnergyTerms e = energy(model, state);
  j["energy_J"] = {{"kinetic", e.kinetic}, {"elastic", e.elastic}, {"short_range", e.shortRange}};
  j["energy_balance_J"] = energyBalanceJson(model, state);
  const DamageBeyondCut beyond = damageBeyondCut(model, state);
  j["damage_beyond_cut"] = {{"margin_horizons", 2},
                            {"bonds", beyond.bonds},
                            {"broken", beyond.broken},
                            {"broken_fraction", beyond.fraction()}};
  nlohmann::json loads = nlohmann::json::array();
  for (std::size_t b = 0; b < model.bodies.size(); ++b) {
    nlohmann::json lb = loadStatistics(state, b);
    lb["body"] = model.bodies[b].spec.name;
    loads.push_back(lb);
  }
  j["loads"] = loads;
  return j;
}

void writeJsonFile(const std::string& path, const nlohmann::json& j) {
  const std::string tmp = path + ".part";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw InputError(path, "cannot write file");
    out << j.dump(2) << "\n";
    if (!out) throw InputError(path, "write failed (disk full?)");
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace propice
