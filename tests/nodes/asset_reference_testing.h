#pragma once
// Test helper of the node tests: the reference a plant would send an asset at its operating point
// (setpoint + offset, its FFR/FCR reserves, the default FFR shape and deadbands).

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

}  // namespace hpp::test_support
