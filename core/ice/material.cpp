// PMB constants from elastic and fracture properties.
#include "core/ice/material.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace propice {

double pmbMicromodulus(double bulkModulus, double horizon) {
  return 18.0 * bulkModulus / (std::numbers::pi * std::pow(horizon, 4));
}

double pmbCriticalStretch(double fractureEnergy, double bulkModulus, double horizon) {
  return std::sqrt(5.0 * fractureEnergy / (9.0 * bulkModulus * horizon));
}

double pmbFractureEnergy(double criticalStretch, double bulkModulus, double horizon) {
  return 9.0 * bulkModulus * horizon * criticalStretch * criticalStretch / 5.0;
}

double pmbSofteningRatio(double fractureEnergy, double criticalStretch, double bulkModulus,
                         double horizon) {
  return fractureEnergy / pmbFractureEnergy(criticalStretch, bulkModulus, horizon);
}

double pmbYieldStretch(double compressiveStrength, double youngsModulus) {
  return compressiveStrength / (kUniaxialYieldFactor * youngsModulus);
}

double pmbShortRangeStiffness(const PmbMaterial& material) {
  if (material.shortRangeModulus > 0) return material.shortRangeModulus * material.dx;
  return 15.0 * material.micromodulus * material.volume * material.volume / material.horizon;
}

PmbMaterial makeMaterial(const IceSpec& ice) {
  PmbMaterial m;
  m.density = ice.density;
  m.dx = ice.dx;
  m.volume = ice.dx * ice.dx * ice.dx;
  m.horizon = ice.horizonFactor * ice.dx;
  // Bond-based PMB fixes Poisson's ratio at 1/4 in 3D, so kappa = E / (3 (1 - 2/4)) = 2E/3.
  m.youngsModulus = ice.youngsModulus;
  m.bulkModulus = 2.0 * ice.youngsModulus / 3.0;
  m.micromodulus = ice.micromodulus ? *ice.micromodulus : pmbMicromodulus(m.bulkModulus, m.horizon);
  if (ice.micromodulus) {
    m.bulkModulus = *ice.micromodulus * std::numbers::pi * std::pow(m.horizon, 4) / 18.0;
    m.youngsModulus = 1.5 * m.bulkModulus;
  }
  m.criticalStretch = ice.criticalStretch
                          ? *ice.criticalStretch
                          : pmbCriticalStretch(ice.fractureEnergy, m.bulkModulus, m.horizon);
  m.fractureEnergy = pmbFractureEnergy(m.criticalStretch, m.bulkModulus, m.horizon);
  if (ice.softeningTail) {
    const double ratio =
        pmbSofteningRatio(ice.fractureEnergy, m.criticalStretch, m.bulkModulus, m.horizon);
    // Within round-off of 1 the tail has no length: the brittle law, bit for bit.
    constexpr double kNoTail = 1e-9;
    // Below 1 a tail would dissipate less than none: kept for the model to refuse
    // (core/model/model.cpp names the key); softens() is false for it.
    if (std::abs(ratio - 1) > kNoTail) m.softeningRatio = ratio;
    if (ratio > 1 + kNoTail) m.fractureEnergy = ice.fractureEnergy;
  }
  m.alpha = ice.alpha;
  m.shortRangeModulus = ice.shortRangeModulus.value_or(0);
  m.yieldStretch = ice.compressiveStrength
                       ? pmbYieldStretch(*ice.compressiveStrength, m.youngsModulus)
                       : std::numeric_limits<double>::infinity();
  return m;
}

}  // namespace propice
