#pragma once
// Test helper of the node tests: the reference a plant would send an asset at its operating point
// (setpoint + offset, its FFR/FCR reserves, the default FFR shape and deadbands).

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "host/topology.h"
#include "core/scenario/operating_point.h"
#include "idl/hpp_msgs.h"

namespace hpp::test_support {

inline msg::AssetReference ReferenceOf(const AssetOperatingPoint& a, double offset_mw = 0.0) {
  msg::AssetReference r;
  r.id(a.info.id);
  r.p_ref_mw(a.p_setpoint_mw + offset_mw);
  msg::ReserveVector up;
  up.fcr_mw(a.reserve_up.fcr_mw);
  up.ffr_mw(a.reserve_up.ffr_mw);
  r.reserve_up(up);
  msg::FfrTiming tf;
  tf.rise_s(1.0);
  tf.duration_s(5.0);
  tf.fall_s(5.0);
  r.t_ffr(tf);
  r.db_ffr_hz(0.3);
  r.db_fcr_hz(0.1);
  return r;
}


// A test producer that writes each key on its routed topic (host/topology.h), as the plant,
// HPPC and grid nodes do: one writer per key, created on the first sample of that key.
template <BusMessage T>
class RoutedWriter {
 public:
  RoutedWriter(Bus& bus, std::function<std::string(std::uint32_t)> topic_of) : bus_(bus), topic_of_(std::move(topic_of)) {}
  void Write(T& sample, SimTime t) {
    auto it = writers_.find(sample.id());
    if (it == writers_.end()) it = writers_.emplace(sample.id(), bus_.CreateWriter<T>(topic_of_(sample.id()))).first;
    it->second.Write(sample, t);
  }

 private:
  Bus& bus_;
  std::function<std::string(std::uint32_t)> topic_of_;
  std::map<std::uint32_t, Writer<T>> writers_;
};

// Asset measurements of every plant (one topic per plant), merged in plant order.
class AllAssetMeasurements {
 public:
  AllAssetMeasurements(Bus& bus, const std::string& link) {
    for (std::size_t p = 0; p < kPlantCount; ++p) {
      readers_.push_back(bus.CreateReader<msg::AssetMeasurement>(AssetMeasurementTopic(static_cast<PlantId>(p)), link));
    }
  }
  std::vector<Reader<msg::AssetMeasurement>::Item> Take(SimTime t) {
    std::vector<Reader<msg::AssetMeasurement>::Item> out;
    for (auto& r : readers_) {
      const auto& items = r->Take(t);
      out.insert(out.end(), items.begin(), items.end());
    }
    return out;
  }
  std::vector<std::shared_ptr<Reader<msg::AssetMeasurement>>> readers_;
};

}  // namespace hpp::test_support
