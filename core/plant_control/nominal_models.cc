#include "core/plant_control/nominal_models.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/control/param_check.h"

namespace hpp {

const char* ToString(AssetKind kind) {
  switch (kind) {
    case AssetKind::kWt: return "wt";
    case AssetKind::kPv: return "pv";
    case AssetKind::kEs: return "es";
  }
  return "?";
}

AssetKind ParseAssetKind(const std::string& text) {
  if (text == "wt") return AssetKind::kWt;
  if (text == "pv") return AssetKind::kPv;
  if (text == "es") return AssetKind::kEs;
  throw std::invalid_argument("ParseAssetKind: unknown asset kind '" + text +
                              "' (expected wt, pv or es)");
}

void NominalAssetParams::Validate() const {
  constexpr const char* kBlock = "NominalAssetParams";
  param_check::Positive(kBlock, "setpoint_lag_s", setpoint_lag_s);
  param_check::Finite(kBlock, "setpoint_lag_s", setpoint_lag_s);
  param_check::Positive(kBlock, "pv_current_time_constant_s", pv_current_time_constant_s);
  param_check::Finite(kBlock, "pv_current_time_constant_s", pv_current_time_constant_s);
  param_check::Positive(kBlock, "es_order_time_constant_s", es_order_time_constant_s);
  param_check::Finite(kBlock, "es_order_time_constant_s", es_order_time_constant_s);
  param_check::Positive(kBlock, "es_current_time_constant_s", es_current_time_constant_s);
  param_check::Finite(kBlock, "es_current_time_constant_s", es_current_time_constant_s);
  wt_converter.Validate();
}

TransferFunction ToTransferFunction(const WtConverterTf& tf) {
  return TransferFunction(Polynomial(tf.num), Polynomial(tf.den));
}

TransferFunction NominalAssetModel(AssetKind kind, const NominalAssetParams& params) {
  params.Validate();
  switch (kind) {
    case AssetKind::kWt:
      return ToTransferFunction(WtConverter::TransferFunction(params.wt_converter));
    case AssetKind::kPv:
      return TransferFunction::FirstOrderLag(params.pv_current_time_constant_s);
    case AssetKind::kEs:
      return TransferFunction::FirstOrderLag(params.es_order_time_constant_s) *
             TransferFunction::FirstOrderLag(params.es_current_time_constant_s);
  }
  throw std::invalid_argument("NominalAssetModel: unknown asset kind");
}

TransferFunction NominalSetpointLag(const NominalAssetParams& params) {
  params.Validate();
  return TransferFunction::FirstOrderLag(params.setpoint_lag_s);
}

TransferFunction NominalPlantModel(AssetKind kind, const NominalAssetParams& params) {
  return NominalSetpointLag(params) * NominalAssetModel(kind, params);
}

TransferFunction ReducedAssetModel(AssetKind kind, const NominalAssetParams& params) {
  if (kind != AssetKind::kWt) return NominalAssetModel(kind, params);
  params.Validate();
  const WtConverterParams& c = params.wt_converter;
  return TransferFunction(Polynomial({c.ki_pc_msc, c.kp_pc_msc}),
                          Polynomial({c.ki_pc_msc, 1.0 + c.kp_pc_msc, c.t_cc_msc_s}));
}

TransferFunction ReducedPlantModel(AssetKind kind, const NominalAssetParams& params) {
  return NominalSetpointLag(params) * ReducedAssetModel(kind, params);
}

TransferFunction ClosedLoopPlantModel(const TransferFunction& g_n, double kp, double ki) {
  constexpr const char* kBlock = "ClosedLoopPlantModel";
  param_check::NonNegative(kBlock, "kp", kp);
  param_check::NonNegative(kBlock, "ki", ki);
  param_check::Finite(kBlock, "kp", kp);
  param_check::Finite(kBlock, "ki", ki);
  if (kp == 0.0 && ki == 0.0) param_check::Fail(kBlock, "kp + ki", "> 0", kp + ki);
  return Feedback(MakePi(kp, ki) * g_n);
}

PiTuningTargets PlantPiTargets() {
  PiTuningTargets t;
  t.bandwidth_hz = 0.25;
  t.phase_margin_deg = 150.0;
  t.definition = BandwidthDefinition::kCrossover;
  return t;
}

PiTuningResult TunedPlantGains(const TransferFunction& g_n) { return TunePi(g_n, PlantPiTargets()); }

}  // namespace hpp
