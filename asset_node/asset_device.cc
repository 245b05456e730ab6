#include "asset_node/asset_device.h"

#include <algorithm>

namespace hpp {
namespace {

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

}  // namespace

AssetDevice::AssetDevice(AssetKind kind, const AssetGroupSpec& spec) : device_([&]() -> decltype(device_) {
      switch (kind) {
        case AssetKind::kWt:
          return Wt{WindTurbine(spec.wt), WindSpeedSeries(spec.wind_speed_m_s), {}};
        case AssetKind::kPv:
          return Pv{PvBlock(spec.pv), WindSpeedSeries(spec.irradiance_w_m2), spec.ambient_c, {}};
        case AssetKind::kEs:
          break;
      }
      return Es{Battery(spec.es), {}};
    }()) {}

void AssetDevice::Initialise(double p_setpoint_mw) {
  std::visit(Overloaded{
                 [&](Wt& d) {
                   const double v = d.wind.At(0.0);
                   d.state = d.model.SteadyState(v, p_setpoint_mw);
                   const auto o = d.model.Output(d.state, v);
                   out_ = {o.p_mw, o.p_available_mw, 0.0, 0.0};
                 },
                 [&](Pv& d) {
                   PvBlockInput in{p_setpoint_mw, d.irradiance.At(0.0), d.ambient_c};
                   d.state = d.model.InitialState(in);
                   const auto o = d.model.Step(d.state, in, 0.0);
                   out_ = {o.p_mw, o.p_available_mw, 0.0, 0.0};
                 },
                 [&](Es& d) {
                   d.state = d.model.InitialState(p_setpoint_mw);
                   const auto o = d.model.Step(d.state, p_setpoint_mw, 0.0);
                   out_ = {o.p_mw, o.p_discharge_available_mw, -o.p_charge_available_mw, o.soc};
                 },
             },
             device_);
}

void AssetDevice::Trip() {
  tripped_ = true;
  out_ = {0.0, 0.0, 0.0, out_.soc_pu};
}

void AssetDevice::Reconnect(double t_s) {
  tripped_ = false;
  std::visit(Overloaded{
                 [&](Wt& d) {
                   const double v = d.wind.At(t_s);
                   d.state = d.model.SteadyState(v, 0.0);
                   const auto o = d.model.Output(d.state, v);
                   out_ = {o.p_mw, o.p_available_mw, 0.0, 0.0};
                 },
                 [&](Pv& d) {
                   PvBlockInput in{0.0, d.irradiance.At(t_s), d.ambient_c};
                   d.state = d.model.InitialState(in);
                   const auto o = d.model.Step(d.state, in, 0.0);
                   out_ = {o.p_mw, o.p_available_mw, 0.0, 0.0};
                 },
                 [&](Es& d) {
                   const auto o = d.model.Step(d.state, 0.0, 0.0);
                   out_ = {o.p_mw, o.p_discharge_available_mw, -o.p_charge_available_mw, o.soc};
                 },
             },
             device_);
}

AssetDeviceOutput AssetDevice::Step(double p_order_mw, double t_s, double dt_s) {
  if (tripped_) return out_;
  std::visit(Overloaded{
                 [&](Wt& d) {
                   const auto o = d.model.Step(d.state, d.wind.At(t_s), p_order_mw, dt_s);
                   out_ = {o.p_mw, o.p_available_mw, 0.0, 0.0};
                 },
                 [&](Pv& d) {
                   const auto o = d.model.Step(d.state, {p_order_mw, d.irradiance.At(t_s), d.ambient_c}, dt_s);
                   out_ = {o.p_mw, o.p_available_mw, 0.0, 0.0};
                 },
                 [&](Es& d) {
                   const auto o = d.model.Step(d.state, p_order_mw, dt_s);
                   out_ = {o.p_mw, o.p_discharge_available_mw, -o.p_charge_available_mw, o.soc};
                 },
             },
             device_);
  return out_;
}

}  // namespace hpp
