#include "raster/clip.h"

#include <utility>

namespace glint {

// Signed distance to plane i: inside when >= 0. Planes: x >= -w, x <= w, y >= -w, y <= w, z >= -w, z <= w.
static inline float planeDistance(const glm::vec4& p, int plane) {
  switch (plane) {
    case 0: return p.w + p.x;
    case 1: return p.w - p.x;
    case 2: return p.w + p.y;
    case 3: return p.w - p.y;
    case 4: return p.w + p.z;
    default: return p.w - p.z;
  }
}

unsigned outcode(const glm::vec4& p) {
  unsigned code = 0;
  for (int i = 0; i < 6; ++i)
    if (!(planeDistance(p, i) >= 0.0f)) code |= 1u << i;  // NaN counts as outside
  return code;
}

int clipPolygonFlags(const ClipVertex in[3], int varyings, unsigned planes, ClipVertex out[kMaxClipVertices],
                     unsigned char flags[kMaxClipVertices]) {
  ClipVertex bufA[kMaxClipVertices + 1], bufB[kMaxClipVertices + 1];
  unsigned char flagA[kMaxClipVertices + 1], flagB[kMaxClipVertices + 1];
  ClipVertex* src = bufA;
  ClipVertex* dst = bufB;
  unsigned char* srcFlags = flagA;
  unsigned char* dstFlags = flagB;
  int n = 3;
  for (int i = 0; i < 3; ++i) {
    src[i] = in[i];
    srcFlags[i] = kEdgeOriginal | kVertexOriginal;
  }
  for (int plane = 0; plane < 6 && n > 0; ++plane) {
    if (!(planes & (1u << plane))) continue;
    int m = 0;
    for (int i = 0; i < n; ++i) {
      const ClipVertex& a = src[i];
      const ClipVertex& b = src[(i + 1) % n];
      const unsigned char edge = srcFlags[i] & kEdgeOriginal;
      float da = planeDistance(a.pos, plane), db = planeDistance(b.pos, plane);
      bool ina = da >= 0.0f, inb = db >= 0.0f;
      if (ina) {
        dstFlags[m] = srcFlags[i];
        dst[m++] = a;
      }
      if (ina != inb) {
        // Always from the inside vertex, so that a shared edge clips to the same point from both
        // triangles (no cracks). Leaving (a in): the new vertex starts an edge along the plane;
        // entering (b in): it starts the rest of the edge a -> b.
        const ClipVertex& p = ina ? a : b;
        const ClipVertex& q = ina ? b : a;
        float dp = ina ? da : db, dq = ina ? db : da;
        float t = dp / (dp - dq);
        dstFlags[m] = (ina ? 0 : edge) | (plane < 4 ? kVertexOnSide : 0);
        ClipVertex& v = dst[m++];
        v.pos = p.pos + t * (q.pos - p.pos);
        for (int k = 0; k < varyings; ++k) v.var[k] = p.var[k] + t * (q.var[k] - p.var[k]);
      }
    }
    n = m;
    std::swap(src, dst);
    std::swap(srcFlags, dstFlags);
  }
  for (int i = 0; i < n; ++i) {
    out[i] = src[i];
    flags[i] = srcFlags[i];
  }
  return n;
}

int clipPolygon(const ClipVertex in[3], int varyings, unsigned planes, ClipVertex out[kMaxClipVertices]) {
  unsigned char flags[kMaxClipVertices];
  return clipPolygonFlags(in, varyings, planes, out, flags);
}

}  // namespace glint
