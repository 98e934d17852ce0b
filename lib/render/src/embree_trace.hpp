#pragma once
/// @file rtcIntersect{4,8,16} as overloads of one name, so that one template serves the three
/// packet widths (private to lib/render).
#include <embree3/rtcore.h>

namespace beyond::render_detail {

inline void trace(const int* valid, RTCScene s, RTCIntersectContext* c, RTCRayHit4* rh) {
  rtcIntersect4(valid, s, c, rh);
}
inline void trace(const int* valid, RTCScene s, RTCIntersectContext* c, RTCRayHit8* rh) {
  rtcIntersect8(valid, s, c, rh);
}
inline void trace(const int* valid, RTCScene s, RTCIntersectContext* c, RTCRayHit16* rh) {
  rtcIntersect16(valid, s, c, rh);
}

}  // namespace beyond::render_detail
