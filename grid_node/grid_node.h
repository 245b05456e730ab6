#pragma once
// Grid node: the single-bus power system (swing, governors, AGC), the PoC meters of the three
// plants and of the HPP, and the system operator's events. Lockstep time master (host/).
//
// Every exchange period (default 20 ms) at tick t:
//   1. take the asset measurements visible at t (asset->grid, the physical coupling) and keep
//      each asset's latest terminal power;
//   2. publish the grid frequency of time t (to the assets, which measure it through their PLL),
//      the PoC meter samples (plant sums and the HPP sum of the asset powers, plus seeded band-
//      limited noise; id 0 = HPP, 1..3 = plants) and the operator command (AGC flag, P_FRR_set);
//   3. integrate the power system over [t, t + period) with the HPP injection held (RK4 in
//      sub-steps of at most 1 ms; load steps, AGC start and unit trips land on their exact time).
//
// Meter faults (Scenario::FaultsOfMeter) act on the published sample of the meter from the first
// tick >= at_s to the first tick >= until_s: meter_freeze repeats the last published sample (p and
// f; the noise stream keeps running underneath), meter_bias adds (p_bias_mw, f_bias_hz). A frozen
// meter ignores biases; when it thaws it publishes live values again.
//
// Lifecycle: MakeGridNodeParams reads everything the node needs from the scenario (configure);
// the constructor creates the endpoints and the initial state (activate); Tick reads only the
// params, the node's state and its inputs.

#include <array>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bus/bus.h"
#include "core/physics/poc_meter.h"
#include "core/physics/power_system.h"
#include "core/scenario/operating_point.h"
#include "host/emulator_node.h"
#include "host/topology.h"
#include "idl/hpp_msgs.h"

namespace hpp {

// Everything the grid node takes from the scenario and the operating point, resolved once.
struct GridNodeParams {
  explicit GridNodeParams(Topology t) : topology(std::move(t)) {}

  struct Meter {
    std::uint32_t id = 0;           // kHppId or a plant id
    PocMeterParams params;          // with the rating of the HPP or the plant
    std::uint64_t seed = 0;         // of its noise stream
    std::vector<FaultSpec> faults;  // freeze / bias of this meter
  };
  Topology topology;
  PowerSystemParams power_system;   // with the scenario's power-system events
  double p_hpp_start_mw = 0.0;
  std::vector<std::pair<std::uint32_t, double>> asset_start_mw;  // (id, P at t = 0), id order
  std::vector<Meter> meters;                                     // HPP first, then present plants
  std::vector<EventSpec> operator_events;  // agc_on, agc_off, frr_set, in scenario order
};

GridNodeParams MakeGridNodeParams(const Scenario& scenario, const OperatingPoint& start);

class GridNode final : public EmulatorNode {
 public:
  GridNode(GridNodeParams params, Bus& bus);

  std::string name() const override { return "grid"; }
  std::uint32_t id() const override { return kGridNodeId; }
  NodeSchedule schedule() const override { return p_.topology.grid_schedule; }
  std::vector<const ReaderBase*> gated_inputs() const override { return {assets_in_.get()}; }
  void Tick(SimTime t) override;

 private:
  // A topic whose reader ticks slower than the grid: every tick goes to the record, and only the
  // report ticks (Topology::Reports) to the reader, through a writer of its own, so the reader
  // sees contiguous sequence numbers.
  template <BusMessage T>
  struct Reported {
    Reported(Bus& bus, const std::string& topic, int readers, Topology::Reports r)
        : recorded(bus.CreateWriter<T>(topic, RecordOnly())),
          sent(bus.CreateWriter<T>(topic, NotRecorded(Peers(readers)))),
          reports(std::move(r)) {}
    void Write(T& sample, SimTime t) {
      recorded.Write(sample, t);
      if (reports.SendsAt(t)) sent.Write(sample, t);
    }
    Writer<T> recorded;
    Writer<T> sent;
    Topology::Reports reports;
  };

  struct Meter {
    std::uint32_t id;
    PocMeter meter;
    PocMeterState state;
    std::vector<FaultSpec> faults;  // freeze / bias of this meter
    double last_p_mw = 0.0;         // last published sample (held by a freeze)
    double last_f_hz = 0.0;
    bool published = false;
    Reported<msg::MeterSample> out;  // its own topic (host/topology.h, routing)
  };

  const GridNodeParams p_;
  PowerSystem power_system_;
  PowerSystemState state_;
  std::map<std::uint32_t, double> asset_p_mw_;  // latest terminal power per asset
  std::vector<Meter> meters_;                   // HPP first, then present plants
  bool agc_on_ = false;
  double p_frr_set_mw_ = 0.0;

  std::shared_ptr<Reader<msg::AssetMeasurement>> assets_in_;  // every asset (hpp/asset_output)
  Writer<msg::GridFrequency> frequency_out_;
  Reported<msg::OperatorCommand> operator_out_;  // to the HPPC
};

}  // namespace hpp
