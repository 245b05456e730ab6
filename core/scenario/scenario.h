#pragma once
// A run's scenario (SPEC §8): plant composition and parameters, control strategy and mode, time
// steps, link models, events. Loaded from YAML by LoadScenario with strict checking: every error
// names file, line, field and what was expected (core/config/config_node.h), unknown keys are
// refused, and cross-field rules (periods that are multiples of the base step, deadbands below
// f_n, ...) are checked here once so that every node can trust the struct.
//
// Entity ids (keys of every DDS topic) are fixed by the scenario's composition:
//   0 = the HPP (its PoC meter, the HPPC's diagnostics), 1 = WPP, 2 = SPP, 3 = ESS,
//   assets 1000·plant + i (i = 1..count): WT 1001.., PV 2001.., ES 3001..,
//   node ids for the lifecycle topic: assets and plants as above, grid 100, HPPC 101,
//   recorder 102.

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "core/link/link_model.h"
#include "core/config/config_node.h"
#include "core/control/asset_controller.h"
#include "core/lti/discretize.h"
#include "core/physics/battery.h"
#include "core/physics/frequency_meter.h"
#include "core/physics/poc_meter.h"
#include "core/physics/power_system.h"
#include "core/physics/pv_block.h"
#include "core/physics/wind/wind_turbine.h"
#include "core/plant_control/nominal_models.h"
#include "core/plant_control/plant_controller.h"
#include "core/plant_control/reserve_dispatch.h"
#include "core/time/sim_time.h"

namespace hpp {

inline constexpr std::uint32_t kHppId = 0;
inline constexpr std::uint32_t kGridNodeId = 100;
inline constexpr std::uint32_t kHppcNodeId = 101;
inline constexpr std::uint32_t kRecorderNodeId = 102;
inline constexpr std::uint32_t PlantEntityId(PlantId p) { return static_cast<std::uint32_t>(p) + 1; }
inline constexpr std::uint32_t AssetEntityId(PlantId p, int index_from_1) {
  return 1000u * PlantEntityId(p) + static_cast<std::uint32_t>(index_from_1);
}
// Plant of an asset id (1001 -> WPP ...).
PlantId PlantOfAsset(std::uint32_t asset_id);

// Asset kinds (AssetKind: kWt, kPv, kEs) come from core/plant_control/nominal_models.h.
AssetKind AssetKindOf(PlantId p);

enum class TimeModeSpec { kLockstep, kRealTime };
enum class Architecture { kDistributed, kCentralized };
// Compensation strategies: CompensationStrategy (core/plant_control/plant_controller.h).
using Strategy = CompensationStrategy;
const char* ToString(Architecture a);

struct TimingSpec {
  TimeModeSpec mode = TimeModeSpec::kLockstep;
  double speed = 1.0;                       // real time: sim seconds per wall second
  SimTime duration = SimTime::FromWholeSeconds(600);
  SimTime base_step = kDefaultBaseStep;     // 10 ms
  SimTime asset_period = SimTime::FromMilliseconds(20);  // grid <-> asset exchange
  SimTime physics_substep = kOneMillisecond;             // device and grid integration
  SimTime plant_period = SimTime::FromMilliseconds(100);
  SimTime hppc_period = SimTime::FromMilliseconds(100);
  double grace_s = 20.0;                    // lockstep: wall-clock grace for a missing input
  // What an asset sends its plant, and what the grid sends as meter samples (to the plants and
  // the HPPC) and operator commands (to the HPPC) (time.plant_inputs): kNewest, only the
  // samples the reader can use at its ticks (host/topology.h); kEveryTick, every producer tick
  // (the same results, five or more times the deliveries at the default periods).
  enum class PlantInputs { kNewest, kEveryTick };
  PlantInputs plant_inputs = PlantInputs::kNewest;
};

struct PiSpec {
  // Either explicit gains (kp, ki) or tuning targets on the nominal model.
  std::optional<double> kp;
  std::optional<double> ki;
  double crossover_hz = 0.25;
  double phase_margin_deg = 150.0;
};

struct FrobSpec {
  int order = 3;
  double omega_c_rad_s = 20.0;
  DiscretizationMethod method = DiscretizationMethod::kTustin;
};

// FC settings the HPPC sends down (paper eqs. 1-6).
struct FcSpec {
  double ffr_deadband_hz = 0.3;
  double fcr_deadband_hz = 0.1;
  double fcr_full_activation_hz = 49.5;  // R_FCR such that the FCR reserve is fully active here
  double ffr_rise_s = 1.0;
  double ffr_duration_s = 5.0;
  double ffr_fall_s = 5.0;
  double ffr_rearm_s = 900.0;
  FfrTiming ffr_timing() const { return {ffr_rise_s, ffr_duration_s, ffr_fall_s}; }
};

struct AssetGroupSpec {
  int count = 0;
  double rated_mw = 0.0;                  // per asset (derived from the device params)
  AssetControllerParams controller;       // C_A1, ramp, watchdog (fc filled by the plant)
  WindTurbineParams wt;                   // kind wt
  PvBlockParams pv;                       // kind pv
  BatteryParams es;                       // kind es
  // Environment: constant or a piecewise-linear series (t_s, value).
  std::vector<std::pair<double, double>> wind_speed_m_s{{0.0, 12.0}};
  std::vector<std::pair<double, double>> irradiance_w_m2{{0.0, 800.0}};
  double ambient_c = 25.0;
};

struct PlantSpec {
  bool present() const { return assets.count > 0; }
  Strategy strategy = Strategy::kFrob;
  PiSpec pi;
  FrobSpec frob;
  AssetGroupSpec assets;
};

struct HppSpec {
  double rating_mw = 100.0;
  double p_ref_mw = 84.0;
  Reserve reserve_up{4.0, 4.0, 2.0};
  Reserve reserve_down{};
  Architecture architecture = Architecture::kDistributed;
  Strategy strategy = Strategy::kFrob;
  // The HPPC is the outer loop of a cascade over the plants' closed loops (0.25 Hz crossover)
  // with two to three samples of delay between them: a crossover about 12x slower and a mostly
  // integral PI (80° margin) keep the cascade stable; 0.05 Hz with 150° (kp 1.3) oscillated at
  // the Nyquist frequency of the 100 ms period in our runs.
  PiSpec pi{std::nullopt, std::nullopt, 0.02, 80.0};
  FrobSpec frob;
  double frr_full_activation_s = 300.0;
  ReserveDispatchParams dispatch;
};

struct GridSpec {
  PowerSystemParams power_system;   // events are filled from the scenario's events
  PocMeterParams meter;             // rating is set per meter (plant / HPP rating)
  FrequencyMeterParams pll;         // per asset
};

enum class EventKind { kLoadStep, kAgcOn, kAgcOff, kFrrSet, kUnitTrip };
struct EventSpec {
  SimTime at;
  EventKind kind = EventKind::kLoadStep;
  double value = 0.0;               // load_step: pu; frr_set: MW; unit_trip: fraction
  GovernedUnit unit = GovernedUnit::kSteam;
};

// Faults executed by the nodes (SPEC §9, `events:` kinds below). Each acts from the first tick
// of the concerned node at or after `at` until the first tick at or after `until` (lockstep:
// deterministic). Asset targets are resolved at load time to asset ids:
//   fc_malfunction  the asset FC (FFR + FCR) outputs 0 (AssetFcSettings::malfunction); the plant
//                   is not told, only the diagnostics topic shows it. Asset node.
//   asset_trip      device disconnected: P = 0, available 0, status TRIPPED, P_d = 0; at `until`
//                   it reconnects from 0 (device re-initialised, setpoint path from 0). Asset node.
//   meter_freeze    PoC meter sample (p and f) holds its last value. Grid node.
//   meter_bias      PoC meter sample + (p_bias_mw, f_bias_hz). Grid node.
//   wind_drop,      the asset's environment series: from `at` a linear ramp over ramp_s from its
//   irradiance_drop value at `at` to to_value, then constant (later points of the series dropped).
//                   Applied at load time (Scenario::AssetSpecOf); `until` is not used.
// Fraction targets (`plant` + `fraction`): round(fraction · n) of the plant's n assets (`all`:
// of all assets), those with the smallest DeriveSeed(seed ^ hash, asset id) where hash depends
// on the event's index in `events:`; so the choice depends only on seed, event index and
// composition, and the same seed always picks the same assets.
enum class FaultKind { kFcMalfunction, kAssetTrip, kMeterFreeze, kMeterBias, kWindDrop, kIrradianceDrop };
const char* ToString(FaultKind k);

// What each fault kind carries (one struct per kind, in FaultKind's order).
struct FcMalfunctionFault {
  std::vector<std::uint32_t> asset_ids;    // ascending
};
struct AssetTripFault {
  std::vector<std::uint32_t> asset_ids;    // ascending
};
struct MeterFreezeFault {
  std::uint32_t meter_id = kHppId;         // 0 HPP, 1..3 plants
};
struct MeterBiasFault {
  std::uint32_t meter_id = kHppId;
  double p_bias_mw = 0.0;
  double f_bias_hz = 0.0;
};
struct WindDropFault {
  std::vector<std::uint32_t> asset_ids;    // WTs, ascending
  double to_m_s = 0.0;
  double ramp_s = 0.0;
};
struct IrradianceDropFault {
  std::vector<std::uint32_t> asset_ids;    // PVs, ascending
  double to_w_m2 = 0.0;
  double ramp_s = 0.0;
};
using FaultAction = std::variant<FcMalfunctionFault, AssetTripFault, MeterFreezeFault, MeterBiasFault,
                                 WindDropFault, IrradianceDropFault>;
static_assert(std::variant_size_v<FaultAction> == static_cast<std::size_t>(FaultKind::kIrradianceDrop) + 1);

struct FaultSpec {
  SimTime at;
  std::optional<SimTime> until;            // unset: to the end of the run
  FaultAction action;

  FaultKind kind() const { return static_cast<FaultKind>(action.index()); }
  template <class T>
  const T* As() const { return std::get_if<T>(&action); }
  // The assets of an asset or environment fault (ascending); empty for a meter fault.
  const std::vector<std::uint32_t>& asset_ids() const;
  // The meter of a meter fault; unset for the others.
  std::optional<std::uint32_t> meter_id() const;
  bool ActiveAt(SimTime t) const { return t >= at && (!until || t < *until); }
  bool Concerns(std::uint32_t asset_id) const;
};

// Process faults (kill / restart of a node): parsed and checked here, executed by the launcher.
struct ProcessFault {
  enum class Kind { kKill, kRestart };
  SimTime at;
  Kind kind = Kind::kKill;
  std::string node_name;       // "hppc", "wpp", "spp", "ess" or an asset name ("wt01")
  std::uint32_t node_id = 0;   // lifecycle node id (kHppcNodeId, plant or asset id)
};

// What the recorder writes into RUN/record (scenario section `record:`).
//   compress  true (default): one gzip-compressed CSV per topic, <topic>.csv.gz; false: <topic>.csv
//   level     gzip level 1..9 of a compressed record (default kDefaultLevel)
//   decimate  {topic: k}: of every key of that topic only the samples with seq % k == 0 are
//             written (every k-th producer tick, the first included). The completeness check and
//             the metrics of summary.json still see every sample; only the files are thinner.
struct RecordSpec {
  // Level 1: the reference run's record (benchmark_wpp_ess.yaml, 306 MB as plain CSV) becomes
  // 43 MB for about 0.5 s more writing time; level 6 gives 32 MB but adds about 6 s (measured,
  // README "Record size").
  static constexpr int kDefaultLevel = 1;
  bool compress = true;
  int level = kDefaultLevel;
  std::map<std::string, std::uint32_t> decimate;  // topic -> k >= 2 (a topic given k = 1 is left out)

  std::uint32_t DecimationOf(const std::string& topic) const {
    const auto it = decimate.find(topic);
    return it == decimate.end() ? 1u : it->second;
  }
};
// The topics of a record, one file each (the names `record.decimate` accepts).
const std::vector<std::string>& RecordTopicNames();

struct AssetInfo {
  std::uint32_t id = 0;
  PlantId plant = PlantId::kWpp;
  AssetKind kind = AssetKind::kWt;
  int index = 0;          // 1-based within its plant
  std::string name;       // "wt01"
  double rated_mw = 0.0;
};

// What the launcher does when a node process dies unplanned (issue #12; launch/unplanned_faults.h).
// Restarts are scenario restarts: a lockstep run is replayed with the death as a scenario kill
// and, with on_crash, a restart; in real time the new process is started with that restart
// while the run goes on.
struct SupervisionSpec {
  enum class Restart { kNever, kOnCrash };
  Restart restart = Restart::kNever;
  double restart_delay_s = 1.0;  // simulated seconds from the death to the first restart, > 0
  double restart_backoff = 1.0;  // each further restart of a node waits this factor longer, >= 1
  int max_restarts = 3;          // per node and run, >= 1

  // The restart time after a death at `died_at` when the node was restarted `restarts_before`
  // times already: restart_delay_s x restart_backoff^restarts_before later, rounded up to the
  // base step.
  SimTime RestartAt(SimTime died_at, int restarts_before, SimTime base_step) const;
  // The one rule of both modes for restarting a node that died unplanned: its restart time, or
  // nullopt with the reason in `why_not` (empty with restart: never; else max_restarts reached,
  // or the restart time at or after `run_end`).
  std::optional<SimTime> CrashRestartAt(SimTime died_at, int restarts_before, SimTime base_step, SimTime run_end,
                                        std::string& why_not) const;
};

struct Scenario {
  std::string name;
  std::string source_path;          // file it was read from
  std::uint64_t seed = 1;
  TimingSpec timing;
  GridSpec grid;
  HppSpec hpp;
  FcSpec fc;
  std::array<PlantSpec, kPlantCount> plants;
  LinkTable links;
  std::vector<EventSpec> events;
  std::vector<FaultSpec> faults;               // executed by the asset and grid nodes
  std::vector<ProcessFault> process_faults;    // executed by the launcher
  SupervisionSpec supervision;                 // unplanned deaths (the launcher)
  RecordSpec record;                // how the run's record is written
  std::string resolved_yaml;        // the tree after --set overrides, for the run folder

  PlantSpec& plant(PlantId p) { return plants[static_cast<std::size_t>(p)]; }
  const PlantSpec& plant(PlantId p) const { return plants[static_cast<std::size_t>(p)]; }
  // All assets in id order.
  std::vector<AssetInfo> Assets() const;
  std::vector<AssetInfo> AssetsOf(PlantId p) const;
  double PlantRatingMw(PlantId p) const;
  // Power-system events (load steps, AGC, trips) for the grid node.
  std::vector<PowerSystemEvent> GridEvents() const;
  // The asset group spec of one asset with its environment faults (wind/irradiance drops)
  // applied to the series.
  AssetGroupSpec AssetSpecOf(std::uint32_t asset_id) const;
  // The asset faults (malfunction, trip) of one asset; the meter faults (freeze, bias) of one meter.
  std::vector<FaultSpec> FaultsOfAsset(std::uint32_t asset_id) const;
  std::vector<FaultSpec> FaultsOfMeter(std::uint32_t meter_id) const;
};

// A piecewise-linear series (t_s, value) changed from at_s on: linear from its value at at_s to
// `to` over ramp_s (a step when ramp_s = 0), then held at `to`.
std::vector<std::pair<double, double>> DropSeries(const std::vector<std::pair<double, double>>& series,
                                                  double at_s, double to, double ramp_s);

// Reads `path`, applies `overrides` ("a.b=value"), validates everything. Throws ConfigError.
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides = {});
// Same from text (tests); `source_name` is used in messages.
Scenario ParseScenario(const std::string& text, const std::string& source_name,
                       const std::vector<std::string>& overrides = {});

}  // namespace hpp
