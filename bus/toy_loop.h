#pragma once
// A 3-node toy control loop used by the tests and bench/bus_bench to check the lockstep runtime
// end to end (issue #3): an operator publishes a reference r (OperatorCommand, every 100 ms), a
// PI controller (every 20 ms) computes u = kp (r - y) + ki * integral(r - y) from the latest r and
// plant measurement y, and an integrator plant (every 10 ms) does y += u * dt with the latest u.
// Links: operator->hppc constant 20 ms; hppc->plant uniform [10, 60) ms, keep_order off;
// plant->hppc constant 30 ms with 10 % loss. Each node writes a CSV log of every sample it
// receives and sends; the wall_ columns are the only ones that may differ between runs.
// Scaled variant (bench): n_plants plants with keys 0..n-1; the controller uses the mean of
// their measurements and sends the same u to every key; each plant keeps only its own key.

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "bus/bus.h"
#include "bus/lockstep_runner.h"
#include "idl/hpp_msgs.h"

namespace hpp::toy {

enum class Role { kOperator = 1, kController = 2, kPlant = 3 };
Role ParseRole(const std::string& name);  // "operator" | "controller" | "plant"
std::string RoleName(Role role);

inline constexpr std::uint32_t kMasterId = 0;
inline constexpr std::uint32_t kToyKey = 0;
// Lifecycle member id of a node: operator 1, controller 2, plant with key k: 3 + k.
std::uint32_t MemberId(Role role, std::uint32_t plant_key);

BusConfig ToyBusConfig(std::uint64_t seed);

// One toy node; logs to `log` (owned by the caller, may be shared by several nodes).
class ToyNode final : public LockstepNode {
 public:
  ToyNode(Role role, Bus& bus, std::FILE* log, std::chrono::milliseconds grace, std::uint32_t plant_key = kToyKey,
          std::uint32_t n_plants = 1);
  std::string name() const override { return RoleName(role_); }
  NodeSchedule schedule() const override;
  void Tick(SimTime t) override;
  LockstepGate& gate() { return gate_; }

 private:
  void Log(SimTime t, const char* event, std::uint32_t key, std::int64_t stamp_ns, std::uint64_t seq, double value,
           std::int64_t wall_send_ns, std::int64_t wall_recv_ns);

  Role role_;
  std::FILE* log_;
  LockstepGate gate_;
  std::unique_ptr<Writer<msg::OperatorCommand>> op_writer_;
  std::unique_ptr<Writer<msg::PlantReference>> ref_writer_;
  std::unique_ptr<Writer<msg::PlantMeasurement>> meas_writer_;
  std::shared_ptr<Reader<msg::OperatorCommand>> op_reader_;
  std::shared_ptr<Reader<msg::PlantReference>> ref_reader_;
  std::shared_ptr<Reader<msg::PlantMeasurement>> meas_reader_;
  std::uint32_t plant_key_;
  std::uint32_t n_plants_;
  std::vector<double> y_by_key_;
  double r_ = 0.0, y_ = 0.0, u_ = 0.0, integral_ = 0.0;
};

// Removes the wall_ columns (the last two) from every line of a toy log.
std::string StripWallColumns(const std::string& log_text);
std::string ReadFile(const std::string& path);

}  // namespace hpp::toy
