#include "core/physics/wind/wt_converter.h"

#include <algorithm>
#include <cmath>

#include "core/physics/wind/wind_check.h"

namespace hpp {

void WtConverterParams::Validate() const {
  constexpr const char* kBlock = "WtConverter";
  wind_check::PositiveFinite(kBlock, "t_cc_msc_s", t_cc_msc_s);
  wind_check::PositiveFinite(kBlock, "kp_pc_msc", kp_pc_msc);
  wind_check::PositiveFinite(kBlock, "ki_pc_msc", ki_pc_msc);
  wind_check::PositiveFinite(kBlock, "t_cc_gsc_s", t_cc_gsc_s);
  wind_check::PositiveFinite(kBlock, "kp_vc_gsc", kp_vc_gsc);
  wind_check::PositiveFinite(kBlock, "ki_vc_gsc", ki_vc_gsc);
  wind_check::PositiveFinite(kBlock, "two_h_dc_s", two_h_dc_s);
  wind_check::PositiveFinite(kBlock, "p_max_pu", p_max_pu);
  wind_check::PositiveFinite(kBlock, "max_substep_s", max_substep_s);
}

WtConverterParams WtConverterParams::Nominal() { return WtConverterParams{}; }

WtConverterParams WtConverterParams::LowerBound() {
  WtConverterParams p;
  p.t_cc_msc_s = 0.001;
  p.kp_pc_msc = 0.05;
  p.ki_pc_msc = 5.0;
  p.t_cc_gsc_s = 0.001;
  p.kp_vc_gsc = 7.5;
  p.ki_vc_gsc = 75.0;
  return p;
}

WtConverterParams WtConverterParams::UpperBound() {
  WtConverterParams p;
  p.t_cc_msc_s = 0.1;
  p.kp_pc_msc = 0.15;
  p.ki_pc_msc = 15.0;
  p.t_cc_gsc_s = 0.1;
  p.kp_vc_gsc = 22.5;
  p.ki_vc_gsc = 225.0;
  return p;
}

namespace {
FirstOrderLagParams LagParams(const WtConverterParams& p, double time_constant_s) {
  p.Validate();
  FirstOrderLagParams l;
  l.time_constant_s = time_constant_s;
  l.y_min = 0.0;
  l.y_max = p.p_max_pu;
  return l;
}

std::vector<double> Multiply(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> c(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) c[i + j] += a[i] * b[j];
  }
  return c;
}
}  // namespace

WtConverter::WtConverter(const WtConverterParams& params)
    : params_(params),
      msc_lag_(LagParams(params, params.t_cc_msc_s)),
      gsc_lag_(LagParams(params, params.t_cc_gsc_s)) {}

double WtConverter::Step(WtConverterState& state, double p_order_pu, double dt_s) const {
  if (!(dt_s > 0.0)) return state.p_gsc.y;
  const double p_max = params_.p_max_pu;
  const double order = std::clamp(p_order_pu, 0.0, p_max);
  const int n = static_cast<int>(std::ceil(dt_s / params_.max_substep_s - 1e-9));
  const double h = dt_s / n;
  for (int i = 0; i < n; ++i) {
    const double e_p = order - state.p_msc.y;
    state.msc_integral_pu =
        std::clamp(state.msc_integral_pu + params_.ki_pc_msc * e_p * h, 0.0, p_max);
    msc_lag_.Step(state.p_msc, params_.kp_pc_msc * e_p + state.msc_integral_pu, h);

    state.v_dc_pu = std::max(
        0.0, state.v_dc_pu + h * (state.p_msc.y - state.p_gsc.y) / params_.two_h_dc_s);

    const double e_v = state.v_dc_pu - 1.0;
    state.gsc_integral_pu =
        std::clamp(state.gsc_integral_pu + params_.ki_vc_gsc * e_v * h, 0.0, p_max);
    gsc_lag_.Step(state.p_gsc, params_.kp_vc_gsc * e_v + state.gsc_integral_pu, h);
  }
  return state.p_gsc.y;
}

WtConverterState WtConverter::SteadyState(double p_pu) const {
  const double p = std::clamp(p_pu, 0.0, params_.p_max_pu);
  WtConverterState s;
  s.msc_integral_pu = p;
  s.p_msc.y = p;
  s.v_dc_pu = 1.0;
  s.gsc_integral_pu = p;
  s.p_gsc.y = p;
  return s;
}

WtConverterTf WtConverter::TransferFunction(const WtConverterParams& p) {
  p.Validate();
  const std::vector<double> msc_num{p.ki_pc_msc, p.kp_pc_msc};
  const std::vector<double> msc_den{p.ki_pc_msc, 1.0 + p.kp_pc_msc, p.t_cc_msc_s};
  const std::vector<double> dc_num{p.ki_vc_gsc, p.kp_vc_gsc};
  const std::vector<double> dc_den{p.ki_vc_gsc, p.kp_vc_gsc, p.two_h_dc_s,
                                   p.two_h_dc_s * p.t_cc_gsc_s};
  return WtConverterTf{Multiply(msc_num, dc_num), Multiply(msc_den, dc_den)};
}

WtConverterTf WtConverter::NominalTransferFunction() {
  return TransferFunction(WtConverterParams::Nominal());
}

double WtConverter::MscDominantPole(const WtConverterParams& p) {
  const double b = 1.0 + p.kp_pc_msc;
  const double disc = b * b - 4.0 * p.t_cc_msc_s * p.ki_pc_msc;
  if (disc < 0.0) return -b / (2.0 * p.t_cc_msc_s);
  // Root of smaller magnitude, written to avoid cancellation: 2c / (−b − sqrt(disc)).
  return -2.0 * p.ki_pc_msc / (b + std::sqrt(disc));
}

bool WtConverter::DcLoopStable(const WtConverterParams& p) {
  return p.two_h_dc_s * p.kp_vc_gsc > p.two_h_dc_s * p.t_cc_gsc_s * p.ki_vc_gsc;
}

}  // namespace hpp
