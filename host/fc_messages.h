#pragma once
// Conversions between the frequency-control settings of core/ (reserve vectors, FFR timing) and
// their IDL messages, shared by the nodes that send or receive references (HPPC, plant, asset).

#include "core/control/asset_fc.h"
#include "idl/hpp_msgs.h"

namespace hpp {

inline msg::ReserveVector ToMsg(const Reserve& r) {
  msg::ReserveVector m;
  m.ffr_mw(r.ffr_mw);
  m.fcr_mw(r.fcr_mw);
  m.frr_mw(r.frr_mw);
  return m;
}

inline Reserve FromMsg(const msg::ReserveVector& m) { return {m.ffr_mw(), m.fcr_mw(), m.frr_mw()}; }

inline msg::FfrTiming ToMsg(const FfrTiming& t) {
  msg::FfrTiming m;
  m.rise_s(t.rise_s);
  m.duration_s(t.duration_s);
  m.fall_s(t.fall_s);
  return m;
}

inline FfrTiming FromMsg(const msg::FfrTiming& m) { return {m.rise_s(), m.duration_s(), m.fall_s()}; }

}  // namespace hpp
