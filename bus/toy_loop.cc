#include "bus/toy_loop.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace hpp::toy {
namespace {

constexpr double kKp = 2.0;
constexpr double kKi = 1.0;

NodeSchedule ScheduleOf(Role role) {
  switch (role) {
    case Role::kOperator: return {SimTime::FromMilliseconds(100), kZeroTime};
    case Role::kController: return {SimTime::FromMilliseconds(20), kZeroTime};
    case Role::kPlant: return {SimTime::FromMilliseconds(10), kZeroTime};
  }
  return {};
}

EndpointOptions Peers(std::uint32_t n = 1) {
  EndpointOptions o;
  o.min_matched = static_cast<int>(n);
  return o;
}

}  // namespace

Role ParseRole(const std::string& name) {
  if (name == "operator") return Role::kOperator;
  if (name == "controller") return Role::kController;
  if (name == "plant") return Role::kPlant;
  throw std::invalid_argument("toy: role must be operator, controller or plant, got '" + name + "'");
}

std::string RoleName(Role role) {
  switch (role) {
    case Role::kOperator: return "operator";
    case Role::kController: return "controller";
    case Role::kPlant: return "plant";
  }
  return "?";
}

std::uint32_t MemberId(Role role, std::uint32_t plant_key) {
  return role == Role::kPlant ? 3 + plant_key : static_cast<std::uint32_t>(role);
}

BusConfig ToyBusConfig(std::uint64_t seed) {
  BusConfig c;
  c.seed = seed;
  LinkModelParams op;
  op.delay_ns = SimTime::FromMilliseconds(20).ns();
  c.links.Set("operator->hppc", op);
  LinkModelParams down;
  down.delay_kind = DelayKind::kUniform;
  down.min_delay_ns = SimTime::FromMilliseconds(10).ns();
  down.max_delay_ns = SimTime::FromMilliseconds(60).ns();
  down.keep_order = false;
  c.links.Set("hppc->plant", down);
  LinkModelParams up;
  up.delay_ns = SimTime::FromMilliseconds(30).ns();
  up.loss_probability = 0.1;
  c.links.Set("plant->hppc", up);
  return c;
}

ToyNode::ToyNode(Role role, Bus& bus, std::FILE* log, std::chrono::milliseconds grace, std::uint32_t plant_key,
                 std::uint32_t n_plants)
    : role_(role), log_(log), gate_(bus.signal(), grace), plant_key_(plant_key), n_plants_(n_plants),
      y_by_key_(n_plants, 0.0) {
  if (n_plants == 0) throw std::invalid_argument("toy: n_plants must be >= 1, got 0");
  switch (role) {
    case Role::kOperator:
      op_writer_ = std::make_unique<Writer<msg::OperatorCommand>>(
          bus.CreateWriter<msg::OperatorCommand>(kTopicOperatorCommand, Peers()));
      break;
    case Role::kController:
      ref_writer_ = std::make_unique<Writer<msg::PlantReference>>(
          bus.CreateWriter<msg::PlantReference>(kTopicPlantReference, Peers(n_plants_)));
      op_reader_ = bus.CreateReader<msg::OperatorCommand>(kTopicOperatorCommand, "operator->hppc", Peers());
      meas_reader_ = bus.CreateReader<msg::PlantMeasurement>(kTopicPlantMeasurement, "plant->hppc", Peers(n_plants_));
      op_reader_->ExpectProducer(kToyKey, ScheduleOf(Role::kOperator));
      for (std::uint32_t k = 0; k < n_plants_; ++k) meas_reader_->ExpectProducer(k, ScheduleOf(Role::kPlant));
      gate_.Watch(*op_reader_);
      gate_.Watch(*meas_reader_);
      break;
    case Role::kPlant:
      meas_writer_ = std::make_unique<Writer<msg::PlantMeasurement>>(
          bus.CreateWriter<msg::PlantMeasurement>(kTopicPlantMeasurement, Peers()));
      EndpointOptions own = Peers();
      own.keys = {plant_key_};  // only this plant's references
      ref_reader_ = bus.CreateReader<msg::PlantReference>(kTopicPlantReference, "hppc->plant", own);
      ref_reader_->ExpectProducer(plant_key_, ScheduleOf(Role::kController));
      gate_.Watch(*ref_reader_);
      break;
  }
}

NodeSchedule ToyNode::schedule() const { return ScheduleOf(role_); }

void ToyNode::Log(SimTime t, const char* event, std::uint32_t key, std::int64_t stamp_ns, std::uint64_t seq,
                  double value, std::int64_t wall_send_ns, std::int64_t wall_recv_ns) {
  std::fprintf(log_, "%lld,%s,%s,%u,%lld,%llu,%.17g,%lld,%lld\n", static_cast<long long>(t.ns()),
               RoleName(role_).c_str(), event, key, static_cast<long long>(stamp_ns),
               static_cast<unsigned long long>(seq), value, static_cast<long long>(wall_send_ns),
               static_cast<long long>(wall_recv_ns));
}

void ToyNode::Tick(SimTime t) {
  switch (role_) {
    case Role::kOperator: {
      msg::OperatorCommand m;
      m.id(kToyKey);
      m.agc_on(true);
      m.p_frr_set_mw(t >= SimTime::FromMilliseconds(1200) ? 2.0 : (t >= SimTime::FromMilliseconds(500) ? 1.0 : 0.0));
      op_writer_->Write(m, t);
      Log(t, "send_r", m.id(), m.stamp_ns(), m.seq(), m.p_frr_set_mw(), m.wall_send_ns(), 0);
      break;
    }
    case Role::kController: {
      for (const auto& i : op_reader_->Take(t)) {
        r_ = i.sample.p_frr_set_mw();
        Log(t, "recv_r", i.sample.id(), i.sample.stamp_ns(), i.sample.seq(), r_, i.sample.wall_send_ns(), i.wall_recv_ns);
      }
      for (const auto& i : meas_reader_->Take(t)) {
        if (i.sample.id() >= n_plants_) continue;
        y_by_key_[i.sample.id()] = i.sample.p_mw();
        Log(t, "recv_y", i.sample.id(), i.sample.stamp_ns(), i.sample.seq(), i.sample.p_mw(), i.sample.wall_send_ns(),
            i.wall_recv_ns);
      }
      double y_sum = 0.0;
      for (double y : y_by_key_) y_sum += y;
      y_ = y_sum / static_cast<double>(n_plants_);
      const double e = r_ - y_;
      integral_ += e * schedule().period.seconds();
      for (std::uint32_t k = 0; k < n_plants_; ++k) {
        msg::PlantReference m;
        m.id(k);
        m.p_ref_mw(kKp * e + kKi * integral_);
        ref_writer_->Write(m, t);
        Log(t, "send_u", m.id(), m.stamp_ns(), m.seq(), m.p_ref_mw(), m.wall_send_ns(), 0);
      }
      break;
    }
    case Role::kPlant: {
      for (const auto& i : ref_reader_->Take(t)) {
        if (i.sample.id() != plant_key_) continue;
        u_ = i.sample.p_ref_mw();
        Log(t, "recv_u", i.sample.id(), i.sample.stamp_ns(), i.sample.seq(), u_, i.sample.wall_send_ns(), i.wall_recv_ns);
      }
      y_ += u_ * schedule().period.seconds();
      msg::PlantMeasurement m;
      m.id(plant_key_);
      m.p_mw(y_);
      meas_writer_->Write(m, t);
      Log(t, "send_y", m.id(), m.stamp_ns(), m.seq(), m.p_mw(), m.wall_send_ns(), 0);
      break;
    }
  }
}

std::string StripWallColumns(const std::string& log_text) {
  std::istringstream in(log_text);
  std::string line, out;
  while (std::getline(in, line)) {
    auto cut = line.rfind(',');
    if (cut != std::string::npos) cut = line.rfind(',', cut - 1);
    out += line.substr(0, cut) + "\n";
  }
  return out;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace hpp::toy
