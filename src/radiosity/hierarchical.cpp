#include "radiosity/hierarchical.h"

#include "core/parallel.h"
#include "radiosity/form_factors.h"
#include "trace/sampling.h"

#include <glint/error.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <tuple>

namespace glint::radiosity {

namespace {

struct Node;

// A link gathers into the node that holds it (the receiver p) from `source` (q).
struct Link {
  Node* source = nullptr;
  double unoccluded = 0.0;  // F̂_pq, unoccluded: a link with none is dropped
  // How much the unoccluded F_pq varies over p, and q's weight in it over q: refinement's error
  // estimates (see HierarchicalOptions::epsilon).
  double receiverRange = 0.0, sourceRange = 0.0;
  double f = -1.0;  // F_pq with visibility, estimated once the link is final; < 0: not yet
};

struct Node {
  Element element;
  // (root index << 32) | heap index in the root's quadtree (root 0, child k of h: 4h + 1 + k): a
  // node's id follows from its place in the tree, never from when or on which thread it was made.
  std::uint64_t id = 0;
  int depth = 0;
  glm::dvec3 radiosity{0.0};  // B: a leaf's own, an inner node's the area-weighted mean of its leaves
  glm::dvec3 gathered{0.0};   // ρ Σ F B over this node's links, before push-pull
  std::vector<Link> links;    // written only by the task that owns this node's root
  // Children are made once, by whichever task first needs them (as receiver or as source).
  std::once_flag splitOnce;
  std::unique_ptr<Node[]> storage;
  std::atomic<Node*> children{nullptr};
};

double channelSum(const glm::dvec3& v) { return v.r + v.g + v.b; }
double channelMax(const glm::dvec3& v) { return std::max({v.r, v.g, v.b}); }

std::uint64_t childId(std::uint64_t id, int k) {
  const std::uint64_t root = id >> 32, heap = id & 0xFFFFFFFFull;
  return (root << 32) | (4 * heap + 1 + std::uint64_t(k));
}

// The four triangles of a split by the edge midpoints, each wound as the parent (the middle one
// is the parent turned by π about its centroid, which keeps the winding).
std::array<std::array<glm::vec3, 3>, 4> quarters(const Element& e) {
  const glm::vec3 v0 = e.vertices[0], v1 = e.vertices[1], v2 = e.vertices[2];
  const glm::vec3 m01 = 0.5f * (v0 + v1), m12 = 0.5f * (v1 + v2), m20 = 0.5f * (v2 + v0);
  return {{{v0, m01, m20}, {m01, v1, m12}, {m20, m12, v2}, {m01, m12, m20}}};
}

Node* split(Node& p) {
  std::call_once(p.splitOnce, [&] {
    auto kids = std::make_unique<Node[]>(4);
    const auto tris = quarters(p.element);
    for (int k = 0; k < 4; ++k) {
      Node& c = kids[std::size_t(k)];
      c.element = makeElement({tris[std::size_t(k)][0], tris[std::size_t(k)][1], tris[std::size_t(k)][2]});
      // Exact quarters of a plane triangle: the parent's plane and a quarter of its area, so that
      // push-pull's area weights are exactly 1/4 and a uniform B stays uniform.
      c.element.area = 0.25 * p.element.area;
      c.element.normal = p.element.normal;
      c.element.reflectance = p.element.reflectance;
      c.element.emission = p.element.emission;
      c.element.object = p.element.object;
      c.id = childId(p.id, k);
      c.depth = p.depth + 1;
      c.radiosity = p.radiosity;  // the best guess until the next push-pull
    }
    p.storage = std::move(kids);
    p.children.store(p.storage.get(), std::memory_order_release);
  });
  return p.children.load(std::memory_order_acquire);
}

Node* childrenOf(const Node& p) { return p.children.load(std::memory_order_acquire); }

struct Context {
  const accel::AccelScene& accel;
  const HierarchicalOptions& options;
  double threshold = 0.0;  // epsilon · E_max
  int receiverGrid = 1, sourceSamples = 1;
};

// Lambert's exact unoccluded values from the centroids of p's four quarters (interior points, so
// never on q's boundary) to q: their mean estimates F_pq, their range how much F_pq varies over p.
struct PointValues {
  double mean = 0.0, range = 0.0;
};
PointValues unoccludedEstimate(const Element& p, const Element& q) {
  const glm::dvec3 v0(p.vertices[0]), v1(p.vertices[1]), v2(p.vertices[2]);
  const std::array<glm::dvec3, 4> points{(4.0 * v0 + v1 + v2) / 6.0, (v0 + 4.0 * v1 + v2) / 6.0,
                                         (v0 + v1 + 4.0 * v2) / 6.0, (v0 + v1 + v2) / 3.0};
  double sum = 0.0, lo = 1e300, hi = -1e300;
  for (const glm::dvec3& x : points) {
    const double f = unoccludedFormFactor(glm::vec3(x), p.normal, q);
    sum += f;
    lo = std::min(lo, f);
    hi = std::max(hi, f);
  }
  return {sum / 4.0, hi - lo};
}

Link makeLink(Node& p, Node& q) {
  const PointValues pq = unoccludedEstimate(p.element, q.element), qp = unoccludedEstimate(q.element, p.element);
  Link link;
  link.source = &q;
  link.unoccluded = pq.mean;
  link.receiverRange = pq.range;
  // q's share of p's gathering, A_q F_qp(y) / A_p, varies over q by this much.
  link.sourceRange = qp.range * q.element.area / p.element.area;
  return link;
}

// F_pq with visibility: a jittered grid of points on p, each with the point estimator's
// LambertTimesVisibility value towards q. The grid is seeded from p's id alone, so all of p's
// links are judged from the same points: Lambert's values from one point over sources that tile
// its hemisphere add up to 1 exactly, and so do p's form factors (but for visibility). The source
// points are seeded from both ids.
double linkFormFactor(const Context& ctx, const Node& p, const Node& q) {
  trace::Rng rng(trace::mix64(p.id ^ 0x243f6a8885a308d3ull));
  const std::uint64_t seed = trace::mix64(p.id ^ trace::mix64(q.id ^ 0x13198a2e03707344ull));
  const int m = ctx.receiverGrid;
  double sum = 0.0;
  std::uint64_t point = 0;
  for (int a = 0; a < m; ++a)
    for (int b = 0; b < m; ++b) {
      const float u = std::fmin((float(a) + rng.uniform()) / float(m), 0x1.fffffep-1f);
      const float v = std::fmin((float(b) + rng.uniform()) / float(m), 0x1.fffffep-1f);
      const glm::vec3 x = sampleElement(p.element, {u, v});
      sum += pointToElementFormFactor(ctx.accel, x, p.element.normal, q.element, ctx.sourceSamples,
                                      trace::mix64(seed + ++point), PointRule::LambertTimesVisibility, p.element.object);
    }
  return sum / double(m * m);
}

bool canSplit(const Context& ctx, const Node& n) {
  return n.depth < ctx.options.maxDepth && 0.25 * n.element.area >= ctx.options.minArea;
}

// HSA's Refine with a BF oracle (see HierarchicalOptions::epsilon): the link stays on p, or is
// replaced by links from p's quarters or to q's quarters, recursively; links that cannot carry
// light (F̂ = 0) are dropped.
void refine(const Context& ctx, Node& p, Link link) {
  if (!(link.unoccluded > 0.0)) return;
  Node& q = *link.source;
  const double brightness = channelMax(p.element.reflectance * q.radiosity);
  const double error = std::max(link.receiverRange, link.sourceRange) * brightness;
  const bool splitP = canSplit(ctx, p), splitQ = canSplit(ctx, q);
  if (error > ctx.threshold && (splitP || splitQ)) {
    // The end over which the exchange varies more; p on a tie.
    if (splitQ && (!splitP || link.sourceRange > link.receiverRange)) {
      Node* kids = split(q);
      for (int k = 0; k < 4; ++k) refine(ctx, p, makeLink(p, kids[k]));
    } else {
      Node* kids = split(p);
      for (int k = 0; k < 4; ++k) refine(ctx, kids[k], makeLink(kids[k], q));
    }
    return;
  }
  if (link.f < 0.0) link.f = linkFormFactor(ctx, p, q);
  p.links.push_back(link);
}

// Re-examines every link of p's subtree with the current radiosities. A link kept as it was keeps
// its form factor; children made by other tasks meanwhile hold no links of this subtree's yet, so
// whether this traversal sees them changes nothing.
void refineTree(const Context& ctx, Node& p) {
  std::vector<Link> old = std::move(p.links);
  p.links.clear();
  for (const Link& link : old) refine(ctx, p, link);
  if (Node* kids = childrenOf(p))
    for (int k = 0; k < 4; ++k) refineTree(ctx, kids[k]);
}

void gatherTree(Node& p) {
  glm::dvec3 sum(0.0);
  for (const Link& link : p.links) sum += link.f * link.source->radiosity;
  p.gathered = p.element.reflectance * sum;
  if (Node* kids = childrenOf(p))
    for (int k = 0; k < 4; ++k) gatherTree(kids[k]);
}

// HSA's PushPull: what was gathered at a node holds for all of its area, so it is pushed down to
// the leaves, which add their emission; each inner node's B is its quarters' mean. `change` sums
// A |ΔB| over the leaves.
glm::dvec3 pushPull(Node& p, glm::dvec3 down, double& change) {
  down += p.gathered;
  glm::dvec3 up(0.0);
  if (Node* kids = childrenOf(p)) {
    for (int k = 0; k < 4; ++k) up += 0.25 * pushPull(kids[k], down, change);
  } else {
    up = p.element.exitance() + down;
    change += p.element.area * channelSum(glm::abs(up - p.radiosity));
  }
  p.radiosity = up;
  return up;
}

// Whether some part of b lies in front of a's plane, beyond the rounding of float vertices.
bool partlyInFront(const Element& a, const Element& b, double slack) {
  for (int k = 0; k < b.vertexCount; ++k)
    if (glm::dot(glm::dvec3(a.normal), glm::dvec3(b.vertices[std::size_t(k)]) - glm::dvec3(a.centroid)) > slack) return true;
  return false;
}

void check(const PatchMesh& patches, const HierarchicalOptions& o) {
  const auto fail = [](const std::string& what) { throw Error("", "", "hierarchical radiosity: " + what); };
  if (!(o.epsilon >= 0.0) || !std::isfinite(o.epsilon)) fail("epsilon must be a non-negative number");
  if (!(o.minArea >= 0.0) || !std::isfinite(o.minArea)) fail("minArea must be a non-negative number");
  if (o.maxDepth < 0 || o.maxDepth > 15) fail("maxDepth must be in [0, 15], not " + std::to_string(o.maxDepth));
  if (o.formFactorSamples < 1) fail("formFactorSamples must be at least 1");
  if (!(o.tolerance > 0.0)) fail("the tolerance must be positive");
  if (o.maxIterations < 0) fail("maxIterations must not be negative");
  if (patches.elements.size() > 0xFFFFFFFFull) fail("too many patches");
  for (const Element& e : patches.elements) {
    if (e.vertexCount != 3) fail("patches must be triangles (from meshPatches)");
    for (int k = 0; k < 3; ++k)
      if (e.vertexIndex[std::size_t(k)] >= patches.positions.size()) fail("a patch's vertex index is out of range");
  }
}

// The leaves in tree order (roots in input order, quarters 0..3), midpoints shared per object
// through a map of (object, lower vertex index, higher vertex index).
struct LeafWriter {
  HierarchicalSolution& out;
  std::map<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>, std::uint32_t> midpoints;

  std::uint32_t midpoint(std::uint32_t object, std::uint32_t a, std::uint32_t b, const glm::vec3& position) {
    const auto [it, inserted] = midpoints.try_emplace({object, std::min(a, b), std::max(a, b)}, 0u);
    if (inserted) {
      // Both triangles of an edge compute 0.5 (a + b) from the same two floats: the same point.
      it->second = std::uint32_t(out.leaves.positions.size());
      out.leaves.positions.push_back(position);
    }
    return it->second;
  }

  void write(const Node& p, const std::array<std::uint32_t, 3>& index) {
    ++out.elements;
    out.links += p.links.size();
    const Node* kids = childrenOf(p);
    if (!kids) {
      Element e = p.element;
      e.vertexIndex = {index[0], index[1], index[2], 0u};
      out.leaves.elements.push_back(e);
      out.radiosity.push_back(p.radiosity);
      return;
    }
    const std::uint32_t o = p.element.object;
    const std::uint32_t m01 = midpoint(o, index[0], index[1], kids[0].element.vertices[1]);
    const std::uint32_t m12 = midpoint(o, index[1], index[2], kids[1].element.vertices[2]);
    const std::uint32_t m20 = midpoint(o, index[2], index[0], kids[0].element.vertices[2]);
    write(kids[0], {index[0], m01, m20});
    write(kids[1], {m01, index[1], m12});
    write(kids[2], {m20, m12, index[2]});
    write(kids[3], {m01, m12, m20});
  }
};

}  // namespace

HierarchicalSolution solveHierarchical(const accel::AccelScene& accel, const PatchMesh& patches,
                                       const HierarchicalOptions& options) {
  check(patches, options);
  const std::size_t n = patches.elements.size();
  const int threads = resolveThreadCount(options.threads);

  std::unique_ptr<Node[]> roots = std::make_unique<Node[]>(n);
  double emitted = 0.0, eMax = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    Node& r = roots[i];
    r.element = patches.elements[i];
    r.id = std::uint64_t(i) << 32;
    r.radiosity = r.element.exitance();
    emitted += r.element.area * channelSum(r.element.exitance());
    eMax = std::max(eMax, channelMax(r.element.exitance()));
  }

  Context ctx{accel, options};
  ctx.threshold = options.epsilon * eMax;
  ctx.receiverGrid = std::max(1, int(std::lround(std::sqrt(std::sqrt(double(options.formFactorSamples))))));
  ctx.sourceSamples = std::max(1, options.formFactorSamples / (ctx.receiverGrid * ctx.receiverGrid));

  HierarchicalSolution s;
  if (emitted > 0.0) {
    // The initial links: every pair of roots that can exchange light, then refined with B = E.
    parallelFor(int(n), threads, [&](int item, int) {
      Node& p = roots[std::size_t(item)];
      const double sp = std::sqrt(p.element.area);
      for (std::size_t j = 0; j < n; ++j) {
        if (j == std::size_t(item)) continue;
        const Element& q = roots[j].element;
        const double slack = 1e-5 * (sp + std::sqrt(q.area));
        if (!partlyInFront(p.element, q, slack) || !partlyInFront(q, p.element, slack)) continue;
        p.links.push_back(makeLink(p, roots[j]));
      }
      refineTree(ctx, p);
    });
    std::vector<double> change(n, 0.0);
    while (s.iterations < options.maxIterations) {
      if (s.iterations > 0)  // BF refinement with the radiosities of the last iteration
        parallelFor(int(n), threads, [&](int item, int) { refineTree(ctx, roots[std::size_t(item)]); });
      parallelFor(int(n), threads, [&](int item, int) { gatherTree(roots[std::size_t(item)]); });
      parallelFor(int(n), threads, [&](int item, int) {
        change[std::size_t(item)] = 0.0;
        pushPull(roots[std::size_t(item)], glm::dvec3(0.0), change[std::size_t(item)]);
      });
      ++s.iterations;
      double total = 0.0;
      for (double c : change) total += c;  // in root order: the same sum for any thread count
      s.remainingFraction = total / emitted;
      if (options.progress) options.progress(s.iterations, s.remainingFraction);
      if (s.remainingFraction < options.tolerance) {
        s.converged = true;
        break;
      }
    }
  } else {
    s.converged = true;  // nothing emits: B = 0 everywhere, no links needed
  }

  s.leaves.positions = patches.positions;
  LeafWriter writer{s, {}};
  for (std::size_t i = 0; i < n; ++i) {
    const auto& vi = patches.elements[i].vertexIndex;
    writer.write(roots[i], {vi[0], vi[1], vi[2]});
    s.leafPatch.resize(s.leaves.elements.size(), std::uint32_t(i));
  }
  return s;
}

}  // namespace glint::radiosity
