// MikkTSpace, step for step. The stages and their names follow the reference (mikktspace.c):
// triangle list → welding → degenerate triangles → per-triangle frames → neighbours → groups
// ("the four rules") → subgroups and their tangent spaces → degenerate fill. All arithmetic is
// float, in the reference's order of operations, so that decisions taken on float values (a
// UV area's sign, a zero test, an equality) come out the same. This file is compiled with
// -ffp-contract=off (src/CMakeLists.txt): a fused multiply-add would round differently.
#include "dgtex/mesh/mikktspace.hpp"

#include "internal/huge_page_allocator.hpp"
#include "vertex_normals.hpp"

#include <algorithm>
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <iterator>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

namespace dgtex {

namespace {

struct V3 {
  float x = 0, y = 0, z = 0;
};

V3 vadd(V3 a, V3 b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
V3 vsub(V3 a, V3 b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
V3 vscale(float s, V3 v) {
  return {s * v.x, s * v.y, s * v.z};
}
float vdot(V3 a, V3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
float length_sq(V3 v) {
  return v.x * v.x + v.y * v.y + v.z * v.z;
}
float length(V3 v) {
  return std::sqrt(length_sq(v));
}
/// v / |v|. Where |v|² underflows to 0 (components below ~1e-19, still above the reference's
/// FLT_MIN zero test) the reference divides by zero and returns inf or NaN; v is kept instead.
V3 normalize(V3 v) {
  const float len = length(v);
  return len > 0 ? vscale(1 / len, v) : v;
}
bool veq(V3 a, V3 b) {
  return a.x == b.x && a.y == b.y && a.z == b.z;
}
bool not_zero(float x) {
  return std::fabs(x) > FLT_MIN;
}
bool vnot_zero(V3 v) {
  return not_zero(v.x) || not_zero(v.y) || not_zero(v.z);
}
/// The component of v ⊥ n, normalised unless it vanishes.
V3 project_normalize(V3 v, V3 n) {
  V3 p = vsub(v, vscale(vdot(n, v), n));
  return vnot_zero(p) ? normalize(p) : p;
}

/// How many corners MikkTSpace takes from a face: 3 (a triangle, [3] = −1), 4 (a quad), or 0
/// (a face it skips: a negative index among the first three).
int face_corners(const std::array<int, 4>& face) {
  return face[0] < 0 || face[1] < 0 || face[2] < 0 ? 0 : face[3] < 0 ? 3 : 4;
}

enum : int {
  kMarkDegenerate = 1,
  kQuadOneDegenerate = 2,
  kGroupWithAny = 4,
  kOrientPreserving = 8,
};

/// A tangent space (STSpace without its bookkeeping).
struct Space {
  V3 os{1, 0, 0};
  float mag_s = 1;
  V3 ot{0, 1, 0};
  float mag_t = 1;
};

/// A corner's result: an index into the spaces (−1: MikkTSpace's default space), how many
/// triangles wrote it (a quad's diagonal corners get two) and the orientation.
struct Slot {
  int space = -1;
  std::uint8_t counter = 0;
  bool orient = false;
};

/// One group's per-member values, computed once: the directions projected ⊥ the vertex normal
/// (all of a group's corners are one welded vertex, so one normal), the corner angle, and the
/// members by triangle number (the reference sums a subgroup in that order).
struct GroupScratch {
  std::vector<V3> os, ot;
  std::vector<float> angle;
  std::vector<std::pair<int, int>> by_triangle;  ///< (triangle, member)
  std::vector<int> left_out;
  std::vector<std::pair<std::array<int, 3>, int>> grid_s, grid_t;
};

struct Tri {
  int corner[3];  ///< slot of the corner (slot_start_[face] + its vertex number)
  int weld[3];    ///< welded vertex
  unsigned char vert_num[3];
  int face;
  int flag = 0;
  int neighbor[3] = {-1, -1, -1};
  int group[3] = {-1, -1, -1};
  V3 os, ot;
  float mag_s = 0, mag_t = 0;
};

/// The corner of `t` at welded vertex `weld` (a good triangle has it at most once).
int corner_at(const Tri& t, int weld) {
  return t.weld[0] == weld ? 0 : t.weld[1] == weld ? 1 : 2;
}

/// The corner of `t` that belongs to group `g`.
int corner_in(const Tri& t, int g) {
  return t.group[0] == g ? 0 : t.group[1] == g ? 1 : 2;
}

/// Twice the signed UV area of `t`'s corners (u, v) — MikkTSpace's orientation test.
float uv_area2(V3 t1, V3 t2, V3 t3) {
  return (t2.x - t1.x) * (t3.y - t1.y) - (t2.y - t1.y) * (t3.x - t1.x);
}

struct Group {
  int weld;  ///< the vertex the group is around
  bool orient;
  int first, count;  ///< its triangles: members[first … first + count)
};

class Solver {
 public:
  Solver(const TangentInput& in, int brute_force_faces)
      : in_(in), brute_force_faces_(brute_force_faces) {}

  std::vector<CornerTangent> run();

 private:
  V3 position(int slot) const { return p_[vertex(slot)]; }
  V3 normal(int slot) const { return n_[vertex(slot)]; }
  V3 texcoord(int slot) const {  // MikkTSpace's texcoord is (u, v, 1)
    const Vec2<float>& t = in_.uvs[std::size_t(vertex(slot))];
    return {t(0), t(1), 1.0f};
  }
  int vertex(int slot) const { return slot_vertex_[std::size_t(slot)]; }

  void build_triangles();
  void weld();
  void mark_degenerate();
  void init_triangles();
  void build_neighbors();
  void build_groups();
  void assign(int tri, int group);
  void generate_tspaces();
  void prepare_group(int g, GroupScratch& w) const;
  bool leaves_out(int g, int i, int j, const GroupScratch& w) const;
  bool leaves_any_out(int g, const GroupScratch& w) const;
  void left_out_of(int g, int k, GroupScratch& w) const;
  Space eval_space(const GroupScratch& w) const;
  void degenerate_epilogue();

  const TangentInput& in_;
  int brute_force_faces_;
  detail::LargeVector<int> slot_start_;   ///< face f's corners are slots slot_start_[f] + 0 … 3
  detail::LargeVector<int> slot_vertex_;  ///< the vertex of each slot
  detail::LargeVector<V3> p_, n_;
  int welds_ = 0;
  detail::LargeVector<Tri> tris_;  ///< good triangles first, then degenerate ones
  int good_ = 0;
  detail::LargeVector<Group> groups_;
  detail::LargeVector<int> members_;
  std::vector<int> stack_;             ///< assign()'s work list
  detail::LargeVector<Space> spaces_;  ///< spaces_[g]: group g's first subgroup's; then the others
  detail::LargeVector<Slot> slots_;
};

// GenerateInitialVerticesIndexList: a quad is split along its shorter UV diagonal (ties: the
// shorter position diagonal, else 0–2), so the split does not depend on the corner order.
void Solver::build_triangles() {
  detail::LargeVector<int> first(in_.faces.size() + 1, 0);  // the face's first triangle
  for (std::size_t f = 0; f < in_.faces.size(); ++f) {
    const std::array<int, 4>& face = in_.faces[f];
    const int corners = face_corners(face);
    first[f + 1] = first[f] + (corners == 0 ? 0 : corners == 3 ? 1 : 2);
  }
  tris_.resize(std::size_t(first.back()));
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, in_.faces.size(), 4096),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t f = range.begin(); f != range.end(); ++f) {
                        const std::array<int, 4>& face = in_.faces[f];
                        if (first[f + 1] == first[f]) continue;
                        const int base = slot_start_[f];
                        Tri* out = tris_.data() + first[f];
                        auto add = [&](int a, int b, int c) {
                          Tri& t = *out++;
                          t.corner[0] = base + a, t.corner[1] = base + b, t.corner[2] = base + c;
                          t.vert_num[0] = (unsigned char)a, t.vert_num[1] = (unsigned char)b;
                          t.vert_num[2] = (unsigned char)c;
                          t.face = int(f);
                        };
                        if (face[3] < 0) {
                          add(0, 1, 2);
                          continue;
                        }
                        const float d02 = length_sq(vsub(texcoord(base + 2), texcoord(base)));
                        const float d13 = length_sq(vsub(texcoord(base + 3), texcoord(base + 1)));
                        bool diagonal_02;
                        if (d02 < d13)
                          diagonal_02 = true;
                        else if (d13 < d02)
                          diagonal_02 = false;
                        else {
                          const float p02 = length_sq(vsub(position(base + 2), position(base)));
                          const float p13 = length_sq(vsub(position(base + 3), position(base + 1)));
                          diagonal_02 = !(p13 < p02);
                        }
                        if (diagonal_02)
                          add(0, 1, 2), add(0, 2, 3);
                        else
                          add(0, 1, 3), add(1, 2, 3);
                      }
                    });
}

// GenerateSharedVerticesIndexList: corners with equal position, normal and uv (float ==, so
// −0 equals +0) are one vertex. By hashing the vertices (not the corners: corners that share a
// vertex index are equal already).
void Solver::weld() {
  const std::size_t n = p_.size();
  auto key = [&](std::size_t v, float out[8]) {
    const Vec2<float>& t = in_.uvs[v];
    const float k[8] = {p_[v].x, p_[v].y, p_[v].z, n_[v].x, n_[v].y, n_[v].z, t(0), t(1)};
    for (int i = 0; i < 8; ++i)
      out[i] = k[i] == 0 ? 0.0f : k[i];  // −0 → +0
  };
  std::size_t size = 16;
  while (size < 2 * n)
    size *= 2;
  detail::LargeVector<int> table(size, -1);
  detail::LargeVector<int> weld_of_vertex(n, -1);
  detail::LargeVector<std::array<float, 8>> keys(n);
  welds_ = 0;
  for (std::size_t v = 0; v < n; ++v) {
    key(v, keys[v].data());
    std::uint64_t h = 1469598103934665603ull;
    for (float x : keys[v]) {
      h ^= std::bit_cast<std::uint32_t>(x);
      h *= 1099511628211ull;
    }
    h ^= h >> 29;
    for (std::size_t i = std::size_t(h) & (size - 1);; i = (i + 1) & (size - 1)) {
      if (table[i] < 0) {
        table[i] = int(v);
        weld_of_vertex[v] = welds_++;
        break;
      }
      if (keys[std::size_t(table[i])] == keys[v]) {
        weld_of_vertex[v] = weld_of_vertex[std::size_t(table[i])];
        break;
      }
    }
  }
  for (Tri& t : tris_)
    for (int k = 0; k < 3; ++k)
      t.weld[k] = weld_of_vertex[std::size_t(vertex(t.corner[k]))];
}

// Degenerate triangles (two equal positions) and DegenPrologue: quads with exactly one
// degenerate half are marked; the good triangles move to the front, keeping their order.
void Solver::mark_degenerate() {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tris_.size(), 8192),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i) {
                        Tri& t = tris_[i];
                        const V3 p0 = position(t.corner[0]), p1 = position(t.corner[1]),
                                 p2 = position(t.corner[2]);
                        if (veq(p0, p1) || veq(p0, p2) || veq(p1, p2)) t.flag |= kMarkDegenerate;
                      }
                    });
  for (std::size_t t = 0; t + 1 < tris_.size();) {
    if (tris_[t].face == tris_[t + 1].face) {
      const bool a = tris_[t].flag & kMarkDegenerate, b = tris_[t + 1].flag & kMarkDegenerate;
      if (a != b) tris_[t].flag |= kQuadOneDegenerate, tris_[t + 1].flag |= kQuadOneDegenerate;
      t += 2;
    } else {
      ++t;
    }
  }
  good_ = int(std::count_if(tris_.begin(), tris_.end(),
                            [](const Tri& t) { return !(t.flag & kMarkDegenerate); }));
  if (good_ < int(tris_.size()))
    std::stable_partition(tris_.begin(), tris_.end(),
                          [](const Tri& t) { return !(t.flag & kMarkDegenerate); });
}

// InitTriInfo: the face's tangent directions (eq. 18, 19 of Mikkelsen's thesis), normalised and
// signed by the UV orientation, and their magnitudes. A face with zero-area UVs, or zero
// magnitudes, may join any group ("group with any").
void Solver::init_triangles() {
  tbb::parallel_for(tbb::blocked_range<int>(0, good_, 8192),
                    [&](const tbb::blocked_range<int>& range) {
                      for (int f = range.begin(); f != range.end(); ++f) {
                        Tri& t = tris_[std::size_t(f)];
                        t.flag |= kGroupWithAny;
                        const V3 v1 = position(t.corner[0]), v2 = position(t.corner[1]),
                                 v3 = position(t.corner[2]);
                        const V3 t1 = texcoord(t.corner[0]), t2 = texcoord(t.corner[1]),
                                 t3 = texcoord(t.corner[2]);
                        const float t21x = t2.x - t1.x, t21y = t2.y - t1.y;
                        const float t31x = t3.x - t1.x, t31y = t3.y - t1.y;
                        const V3 d1 = vsub(v2, v1), d2 = vsub(v3, v1);
                        const float area2 = uv_area2(t1, t2, t3);
                        const V3 os = vsub(vscale(t31y, d1), vscale(t21y, d2));
                        const V3 ot = vadd(vscale(-t31x, d1), vscale(t21x, d2));
                        if (area2 > 0) t.flag |= kOrientPreserving;
                        if (not_zero(area2)) {
                          const float abs_area = std::fabs(area2);
                          const float len_os = length(os), len_ot = length(ot);
                          const float s = (t.flag & kOrientPreserving) == 0 ? -1.0f : 1.0f;
                          if (not_zero(len_os)) t.os = vscale(s / len_os, os);
                          if (not_zero(len_ot)) t.ot = vscale(s / len_ot, ot);
                          t.mag_s = len_os / abs_area;
                          t.mag_t = len_ot / abs_area;
                          if (not_zero(t.mag_s) && not_zero(t.mag_t)) t.flag &= ~kGroupWithAny;
                        }
                      }
                    });
  // The two halves of a quad get one orientation: the first half's if the second may group
  // with any, else that of the half with the larger UV area (ties: the first).
  auto tex_area = [&](const Tri& t) {
    const V3 t1 = texcoord(t.corner[0]), t2 = texcoord(t.corner[1]), t3 = texcoord(t.corner[2]);
    const float a = uv_area2(t1, t2, t3);
    return a < 0 ? -a : a;
  };
  for (int t = 0; t < good_ - 1;) {
    Tri& a = tris_[std::size_t(t)];
    Tri& b = tris_[std::size_t(t) + 1];
    if (a.face != b.face) {
      ++t;
      continue;
    }
    if ((a.flag & kOrientPreserving) != (b.flag & kOrientPreserving)) {
      const bool first = (b.flag & kGroupWithAny) != 0 || tex_area(a) >= tex_area(b);
      Tri& from = first ? a : b;
      Tri& to = first ? b : a;
      to.flag = (to.flag & ~kOrientPreserving) | (from.flag & kOrientPreserving);
    }
    t += 2;
  }
}

// BuildNeighborsFast: edges are matched by their welded end points, in the order of (lower
// vertex, higher vertex, triangle); an edge takes the first later edge of opposite direction
// whose triangle has no neighbour there yet. Edges are bucketed by their lower vertex (a
// counting sort) instead of the reference's global quicksort: the same order.
void Solver::build_neighbors() {
  struct Edge {
    int hi, tri, edge;
    bool forward;  ///< the triangle runs lo → hi along it
  };
  detail::LargeVector<int> start(std::size_t(welds_) + 1, 0);
  for (int f = 0; f < good_; ++f)
    for (int i = 0; i < 3; ++i) {
      const int a = tris_[std::size_t(f)].weld[i],
                b = tris_[std::size_t(f)].weld[i < 2 ? i + 1 : 0];
      ++start[std::size_t(std::min(a, b)) + 1];
    }
  for (std::size_t v = 0; v < std::size_t(welds_); ++v)
    start[v + 1] += start[v];
  detail::LargeVector<Edge> edges(std::size_t(start.back()));
  detail::LargeVector<int> fill(start.begin(), start.end() - 1);
  for (int f = 0; f < good_; ++f)  // in triangle order, so each bucket is sorted by triangle
    for (int i = 0; i < 3; ++i) {
      const int a = tris_[std::size_t(f)].weld[i],
                b = tris_[std::size_t(f)].weld[i < 2 ? i + 1 : 0];
      edges[std::size_t(fill[std::size_t(std::min(a, b))]++)] = {std::max(a, b), f, i, a < b};
    }
  // Each (triangle, edge) lies in one bucket, so buckets are independent.
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, std::size_t(welds_), 4096),
      [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t v = range.begin(); v != range.end(); ++v) {
          Edge* first = edges.data() + start[v];
          Edge* last = edges.data() + start[v + 1];
          std::stable_sort(first, last, [](const Edge& x, const Edge& y) { return x.hi < y.hi; });
          for (Edge* e = first; e != last; ++e) {
            if (tris_[std::size_t(e->tri)].neighbor[e->edge] >= 0) continue;
            for (Edge* o = e + 1; o != last && o->hi == e->hi; ++o) {
              if (o->forward == e->forward || tris_[std::size_t(o->tri)].neighbor[o->edge] >= 0)
                continue;
              tris_[std::size_t(e->tri)].neighbor[e->edge] = o->tri;
              tris_[std::size_t(o->tri)].neighbor[o->edge] = e->tri;
              break;
            }
          }
        }
      });
}

// AssignRecur, with an explicit stack: a triangle joins the group around the vertex if its
// corner there has no group yet and its orientation agrees; a triangle that may group with any
// takes the group's orientation if it is in no group yet (the reference's one order
// dependency, kept). Then the two neighbours across the edges at that corner, left first.
void Solver::assign(int start_tri, int g) {
  std::vector<int>& stack = stack_;
  stack.assign(1, start_tri);
  Group& group = groups_[std::size_t(g)];
  while (!stack.empty()) {
    const int ti = stack.back();
    stack.pop_back();
    Tri& t = tris_[std::size_t(ti)];
    const int i = corner_at(t, group.weld);
    if (t.group[i] >= 0) continue;  // this group already, or another
    if ((t.flag & kGroupWithAny) && t.group[0] < 0 && t.group[1] < 0 && t.group[2] < 0)
      t.flag = (t.flag & ~kOrientPreserving) | (group.orient ? kOrientPreserving : 0);
    if (((t.flag & kOrientPreserving) != 0) != group.orient) continue;
    members_.push_back(ti);
    ++group.count;
    t.group[i] = g;
    const int left = t.neighbor[i], right = t.neighbor[i > 0 ? i - 1 : 2];
    if (right >= 0) stack.push_back(right);
    if (left >= 0) stack.push_back(left);
  }
}

// Build4RuleGroups: every corner of a triangle that may not group with any starts a group
// around its vertex unless it has one.
void Solver::build_groups() {
  members_.reserve(std::size_t(good_) * 3);
  for (int f = 0; f < good_; ++f) {
    for (int i = 0; i < 3; ++i) {
      Tri& t = tris_[std::size_t(f)];
      if ((t.flag & kGroupWithAny) || t.group[i] >= 0) continue;
      const int g = int(groups_.size());
      groups_.push_back({t.weld[i], (t.flag & kOrientPreserving) != 0, int(members_.size()), 0});
      members_.push_back(f);
      groups_.back().count = 1;
      t.group[i] = g;
      const int left = t.neighbor[i], right = t.neighbor[i > 0 ? i - 1 : 2];
      if (left >= 0) assign(left, g);
      if (right >= 0) assign(right, g);
    }
  }
}

Space average(const Space& a, const Space& b) {
  Space r;
  // Equal spaces stay bit-equal (the reference's guard against a split by rounding).
  if (a.mag_s == b.mag_s && a.mag_t == b.mag_t && veq(a.os, b.os) && veq(a.ot, b.ot)) {
    r.mag_s = a.mag_s, r.mag_t = b.mag_t, r.os = a.os, r.ot = b.ot;
  } else {
    r.mag_s = 0.5f * (a.mag_s + b.mag_s);
    r.mag_t = 0.5f * (a.mag_t + b.mag_t);
    r.os = vadd(a.os, b.os);
    r.ot = vadd(a.ot, b.ot);
    if (vnot_zero(r.os)) r.os = normalize(r.os);
    if (vnot_zero(r.ot)) r.ot = normalize(r.ot);
  }
  return r;
}

// GenerateTSpaces with the default threshold cos 180° = −1: within a group, a face's subgroup
// is every member whose projected directions are not exactly opposite to its own (faces of the
// same quad, and faces that may group with any, always join). Equal member lists share one
// space (EvalTspace). A corner reached from two triangles (a quad's diagonal) gets their
// average.
//
// The reference compares every pair of a group's faces, re-projecting each time, and sorts
// each list: quadratic in the faces around a vertex. Here the projections and corner angles
// are computed once per group, a subgroup is named by the members it leaves out, and in large
// groups only directions that can be exactly opposite are compared: a dot product of two unit
// float vectors reaches −1 only within about 1.2e-3 rad of antiparallel, so candidates are
// found in a grid of cell 1/256 around −d. Groups are independent, so they run in parallel;
// almost every group is one subgroup, and the few that are not are finished one at a time.
namespace {

using Cell = std::array<int, 3>;

Cell cell_of(V3 v) {
  return {int(std::floor(v.x * 256)), int(std::floor(v.y * 256)), int(std::floor(v.z * 256))};
}

/// The members whose direction is within a cell of exactly opposite to `d`: (cell, member)
/// pairs sorted by cell, searched in the 27 cells around −d's.
template <class F>
void near_opposite(const std::vector<std::pair<Cell, int>>& grid, V3 d, F&& visit) {
  const Cell c = cell_of(vscale(-1, d));
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        const Cell k{c[0] + dx, c[1] + dy, c[2] + dz};
        auto it = std::lower_bound(
            grid.begin(), grid.end(), k,
            [](const std::pair<Cell, int>& e, const Cell& x) { return e.first < x; });
        for (; it != grid.end() && it->first == k; ++it)
          visit(it->second);
      }
}

}  // namespace

void Solver::prepare_group(int g, GroupScratch& w) const {
  const Group& group = groups_[std::size_t(g)];
  const int* faces = members_.data() + group.first;
  const auto k_faces = std::size_t(group.count);
  w.os.resize(k_faces), w.ot.resize(k_faces), w.angle.resize(k_faces);
  w.by_triangle.resize(k_faces);
  for (std::size_t j = 0; j < k_faces; ++j) {
    const Tri& t = tris_[std::size_t(faces[j])];
    const int i = corner_at(t, group.weld);
    const V3 n = normal(t.corner[i]);
    w.os[j] = project_normalize(t.os, n);
    w.ot[j] = project_normalize(t.ot, n);
    w.by_triangle[j] = {faces[j], int(j)};
    w.angle[j] = 0;
    if (t.flag & kGroupWithAny) continue;  // adds nothing to a space
    const V3 p0 = position(t.corner[i > 0 ? i - 1 : 2]), p1 = position(t.corner[i]),
             p2 = position(t.corner[i < 2 ? i + 1 : 0]);
    const V3 v1 = project_normalize(vsub(p0, p1), n), v2 = project_normalize(vsub(p2, p1), n);
    float c = vdot(v1, v2);
    c = c > 1 ? 1 : (c < -1 ? -1 : c);
    w.angle[j] = float(std::acos(double(c)));
  }
  std::sort(w.by_triangle.begin(), w.by_triangle.end());
  if (int(k_faces) > brute_force_faces_) {
    w.grid_s.clear(), w.grid_t.clear();
    for (std::size_t j = 0; j < k_faces; ++j) {
      if (tris_[std::size_t(faces[j])].flag & kGroupWithAny) continue;  // joins regardless
      w.grid_s.push_back({cell_of(w.os[j]), int(j)});
      w.grid_t.push_back({cell_of(w.ot[j]), int(j)});
    }
    std::sort(w.grid_s.begin(), w.grid_s.end());
    std::sort(w.grid_t.begin(), w.grid_t.end());
  }
}

/// Whether member i leaves member j out of its subgroup (and so j leaves i out).
bool Solver::leaves_out(int g, int i, int j, const GroupScratch& w) const {
  constexpr float threshold_cos = -1.0f;  // (float) cos(180° in float radians)
  const int* faces = members_.data() + groups_[std::size_t(g)].first;
  const Tri& a = tris_[std::size_t(faces[i])];
  const Tri& b = tris_[std::size_t(faces[j])];
  const bool any = ((a.flag | b.flag) & kGroupWithAny) != 0;
  const bool same_face = a.face == b.face;
  return !(any || same_face ||
           (vdot(w.os[std::size_t(i)], w.os[std::size_t(j)]) > threshold_cos &&
            vdot(w.ot[std::size_t(i)], w.ot[std::size_t(j)]) > threshold_cos));
}

bool Solver::leaves_any_out(int g, const GroupScratch& w) const {
  const int count = groups_[std::size_t(g)].count;
  for (int i = 1; i < count; ++i)
    for (int j = 0; j < i; ++j)
      if (leaves_out(g, i, j, w)) return true;
  return false;
}

/// The triangles that member k's subgroup leaves out, sorted, into w.left_out.
void Solver::left_out_of(int g, int k, GroupScratch& w) const {
  const Group& group = groups_[std::size_t(g)];
  const int* faces = members_.data() + group.first;
  const Tri& tf = tris_[std::size_t(faces[k])];
  w.left_out.clear();
  auto test = [&](int j) {
    if (leaves_out(g, k, j, w)) w.left_out.push_back(faces[j]);
  };
  if (group.count <= brute_force_faces_) {
    for (int j = 0; j < group.count; ++j)
      test(j);
  } else if (!(tf.flag & kGroupWithAny)) {
    near_opposite(w.grid_s, w.os[std::size_t(k)], test);
    near_opposite(w.grid_t, w.ot[std::size_t(k)], test);
  }
  std::sort(w.left_out.begin(), w.left_out.end());
  w.left_out.erase(std::unique(w.left_out.begin(), w.left_out.end()), w.left_out.end());
}

/// EvalTspace over the group's members except w.left_out: the corner-angle-weighted mean of
/// the projected directions, in triangle order; faces that may group with any add nothing.
Space Solver::eval_space(const GroupScratch& w) const {
  Space res;
  res.os = {}, res.ot = {}, res.mag_s = 0, res.mag_t = 0;
  float angle_sum = 0;
  auto skip = w.left_out.begin();
  for (const auto& [tri, j] : w.by_triangle) {
    while (skip != w.left_out.end() && *skip < tri)
      ++skip;
    if (skip != w.left_out.end() && *skip == tri) continue;
    const Tri& t = tris_[std::size_t(tri)];
    if (t.flag & kGroupWithAny) continue;
    const float angle = w.angle[std::size_t(j)];
    res.os = vadd(res.os, vscale(angle, w.os[std::size_t(j)]));
    res.ot = vadd(res.ot, vscale(angle, w.ot[std::size_t(j)]));
    res.mag_s += angle * t.mag_s;
    res.mag_t += angle * t.mag_t;
    angle_sum += angle;
  }
  if (vnot_zero(res.os)) res.os = normalize(res.os);
  if (vnot_zero(res.ot)) res.ot = normalize(res.ot);
  if (angle_sum > 0) res.mag_s /= angle_sum, res.mag_t /= angle_sum;
  return res;
}

void Solver::generate_tspaces() {
  const std::size_t n_groups = groups_.size();
  spaces_.assign(n_groups, Space{});
  // member_space[m]: the space of member m (an index into members_) — its group's first
  // subgroup's (the group's index) unless the group has several.
  detail::LargeVector<int> member_space(members_.size());
  detail::LargeVector<std::uint8_t> several(n_groups, 0);
  tbb::enumerable_thread_specific<GroupScratch> scratch;
  auto first_pass = [&](const tbb::blocked_range<std::size_t>& range) {
    GroupScratch& w = scratch.local();
    for (std::size_t g = range.begin(); g != range.end(); ++g) {
      const Group& group = groups_[g];
      prepare_group(int(g), w);
      // Leaving out is symmetric, so one look at each pair (or, in a large group, at each
      // member's near-opposite candidates) tells whether anyone leaves anyone out; if no one
      // does, the group is one subgroup of all its members.
      bool leaves = false;
      if (group.count <= brute_force_faces_) {
        leaves = leaves_any_out(int(g), w);
      } else {
        for (int k = 0; k < group.count && !leaves; ++k) {
          left_out_of(int(g), k, w);
          leaves = !w.left_out.empty();
        }
      }
      several[g] = leaves;
      w.left_out.clear();
      spaces_[g] = eval_space(w);
      std::fill_n(member_space.begin() + group.first, group.count, int(g));
    }
  };
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n_groups, 1024), first_pass);
  // The groups with several subgroups: each distinct left-out list gets a space of its own.
  GroupScratch w;
  std::vector<std::vector<int>> lists;
  std::vector<int> list_space;
  for (std::size_t g = 0; g < n_groups; ++g) {
    if (!several[g]) continue;
    const Group& group = groups_[g];
    prepare_group(int(g), w);
    lists.clear(), list_space.clear();
    for (int k = 0; k < group.count; ++k) {
      left_out_of(int(g), k, w);
      std::size_t l = 0;
      while (l < lists.size() && lists[l] != w.left_out)
        ++l;
      if (l == lists.size()) {
        lists.push_back(w.left_out);
        // The first list's space takes the group's slot (the first pass assumed no one was
        // left out); the others are appended.
        list_space.push_back(l == 0 ? int(g) : int(spaces_.size()));
        if (l == 0)
          spaces_[g] = eval_space(w);
        else
          spaces_.push_back(eval_space(w));
      }
      member_space[std::size_t(group.first + k)] = list_space[l];
    }
  }
  // Write the corners, in the reference's order (a second writer averages: symmetric).
  for (std::size_t g = 0; g < n_groups; ++g) {
    const Group& group = groups_[g];
    for (int k = 0; k < group.count; ++k) {
      const Tri& t = tris_[std::size_t(members_[std::size_t(group.first + k)])];
      const int i = corner_in(t, int(g));
      Slot& out = slots_[std::size_t(t.corner[i])];
      const int space = member_space[std::size_t(group.first + k)];
      if (out.counter == 1) {
        if (out.space != space) {
          spaces_.push_back(average(spaces_[std::size_t(out.space)], spaces_[std::size_t(space)]));
          out.space = int(spaces_.size()) - 1;
        }  // else: the average of a space with itself is itself (the guard above)
        out.counter = 2;
      } else {
        out.space = space;
        out.counter = 1;
      }
      out.orient = group.orient;
    }
  }
}

// DegenEpilogue: a degenerate triangle's corner copies the space of the first good corner with
// the same welded vertex (found through a table, not the reference's quadratic search); the
// missing corner of a quad with one degenerate half copies the good half's corner at the same
// position.
void Solver::degenerate_epilogue() {
  detail::LargeVector<int> first_good(std::size_t(welds_), -1);
  for (int j = 3 * good_ - 1; j >= 0; --j)
    first_good[std::size_t(tris_[std::size_t(j / 3)].weld[j % 3])] = j;
  for (std::size_t t = std::size_t(good_); t < tris_.size(); ++t) {
    const Tri& d = tris_[t];
    if (d.flag & kQuadOneDegenerate) continue;
    for (int i = 0; i < 3; ++i) {
      const int j = first_good[std::size_t(d.weld[i])];
      if (j >= 0)
        slots_[std::size_t(d.corner[i])] =
            slots_[std::size_t(tris_[std::size_t(j / 3)].corner[j % 3])];
    }
  }
  for (int t = 0; t < good_; ++t) {
    const Tri& q = tris_[std::size_t(t)];
    if (!(q.flag & kQuadOneDegenerate)) continue;
    const int present = (1 << q.vert_num[0]) | (1 << q.vert_num[1]) | (1 << q.vert_num[2]);
    const int missing = (present & 2) == 0   ? 1
                        : (present & 4) == 0 ? 2
                        : (present & 8) == 0 ? 3
                                             : 0;
    const int base = slot_start_[std::size_t(q.face)];
    const V3 dst = position(base + missing);
    for (int i = 0; i < 3; ++i)
      if (veq(position(base + q.vert_num[i]), dst)) {
        slots_[std::size_t(base + missing)] = slots_[std::size_t(base + q.vert_num[i])];
        break;
      }
  }
}

std::vector<CornerTangent> Solver::run() {
  p_.resize(in_.positions.size()), n_.resize(in_.positions.size());
  for (std::size_t v = 0; v < p_.size(); ++v) {
    p_[v] = {in_.positions[v](0), in_.positions[v](1), in_.positions[v](2)};
    n_[v] = {in_.normals[v](0), in_.normals[v](1), in_.normals[v](2)};
  }
  slot_start_.resize(in_.faces.size() + 1);
  slot_start_[0] = 0;
  for (std::size_t f = 0; f < in_.faces.size(); ++f) {
    const std::array<int, 4>& face = in_.faces[f];
    const int corners = face_corners(face);
    slot_start_[f + 1] = slot_start_[f] + corners;
  }
  slot_vertex_.resize(std::size_t(slot_start_.back()));
  for (std::size_t f = 0; f < in_.faces.size(); ++f)
    for (int k = slot_start_[f]; k < slot_start_[f + 1]; ++k)
      slot_vertex_[std::size_t(k)] = in_.faces[f][std::size_t(k - slot_start_[f])];
  slots_.assign(slot_vertex_.size(), Slot{});
  build_triangles();
  weld();
  mark_degenerate();
  init_triangles();
  build_neighbors();
  build_groups();
  generate_tspaces();
  degenerate_epilogue();
  std::vector<CornerTangent> out(slots_.size());
  const Space fallback;
  tbb::parallel_for(std::size_t(0), out.size(), [&](std::size_t c) {
    const Slot& s = slots_[c];
    const V3 os = s.space < 0 ? fallback.os : spaces_[std::size_t(s.space)].os;
    out[c].tangent = Vec3<float>(os.x, os.y, os.z);
    out[c].sign = s.orient ? 1.0f : -1.0f;
    out[c].derived = s.counter > 0;
    if (!out[c].tangent.allFinite()) out[c] = CornerTangent{};  // only where the reference's is not
  });
  return out;
}

}  // namespace

MikkTSpaceResult mikktspace(const TangentInput& in) {
  return detail::mikktspace(in, 48);  // up to 48 faces around a vertex, compare every pair
}

MikkTSpaceResult detail::mikktspace(const TangentInput& in, int brute_force_faces) {
  MikkTSpaceResult r;
  const std::size_t n = in.positions.size();
  if (in.normals.size() != n || in.uvs.size() != n) {
    r.error = "normals (" + std::to_string(in.normals.size()) + ") and uvs (" +
              std::to_string(in.uvs.size()) + ") must match the positions (" + std::to_string(n) +
              ")";
    return r;
  }
  if (n > std::size_t(1) << 30 || in.faces.size() > std::size_t(1) << 29) {
    r.error = "too large: at most 2^30 vertices and 2^29 faces";
    return r;
  }
  for (std::size_t v = 0; v < n; ++v)
    if (!in.positions[v].allFinite() || !in.normals[v].allFinite() || !in.uvs[v].allFinite()) {
      r.error = "vertex " + std::to_string(v) + ": non-finite attribute";
      return r;
    }
  for (std::size_t f = 0; f < in.faces.size(); ++f) {
    const std::array<int, 4>& face = in.faces[f];
    if (face_corners(face) == 0) continue;  // skipped, as MikkTSpace skips
    for (int k = 0; k < 4; ++k)
      if (face[std::size_t(k)] >= int(n) || (k < 3 && face[std::size_t(k)] < 0)) {
        r.error = "face " + std::to_string(f) + ": vertex index " +
                  std::to_string(face[std::size_t(k)]) + " out of range (" + std::to_string(n) +
                  " vertices)";
        return r;
      }
  }
  r.corners = Solver(in, brute_force_faces).run();
  return r;
}

MikkTSpaceResult mikktspace_tangents(const Mesh& m) {
  MikkTSpaceResult r;
  if (const std::string e = validate(m); !e.empty()) {
    r.error = e;
    return r;
  }
  std::vector<Vec3<double>> computed_normals;
  const std::vector<Vec3<double>>& normals = detail::vertex_normals(m, computed_normals);
  const std::size_t n = m.positions.size();
  std::vector<Vec3<float>> p(n), nr(n);
  std::vector<Vec2<float>> uv(n, Vec2<float>::Zero());  // none: every UV area is zero
  for (std::size_t v = 0; v < n; ++v) {
    p[v] = m.positions[v].cast<float>();
    nr[v] = normals[v].cast<float>();
    if (!m.uvs.empty()) uv[v] = m.uvs[v].cast<float>();
  }
  std::vector<std::array<int, 4>> triangle_faces;
  if (m.faces.empty()) {
    triangle_faces.reserve(m.triangles.size());
    for (const auto& t : m.triangles)
      triangle_faces.push_back({t[0], t[1], t[2], -1});
  }
  const std::vector<std::array<int, 4>>& faces = m.faces.empty() ? triangle_faces : m.faces;
  MikkTSpaceResult per_face = mikktspace({p, nr, uv, faces});
  if (!per_face.ok() || m.faces.empty()) return per_face;  // triangles: already per corner
  std::vector<std::size_t> first(faces.size() + 1, 0);
  for (std::size_t f = 0; f < faces.size(); ++f)
    first[f + 1] = first[f] + std::size_t(face_corners(faces[f]));
  r.corners.resize(3 * m.triangles.size());
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const std::size_t f = std::size_t(m.triangle_faces[t]);
    const auto& face = faces[f];
    for (std::size_t k = 0; k < 3; ++k) {
      // The face corner that is this triangle corner (validate() checked that there is one).
      const auto c =
          std::size_t(std::find(face.begin(), face.end(), m.triangles[t][k]) - face.begin());
      r.corners[3 * t + k] = per_face.corners[first[f] + c];
    }
  }
  return r;
}

Mesh split_by_corner_tangents(const Mesh& m, const std::vector<CornerTangent>& tangents,
                              std::vector<Vec4<double>>& vertex_tangents) {
  Mesh out = m;
  out.positions.clear(), out.normals.clear(), out.uvs.clear(), out.file_tangents.clear();
  out.faces.clear(), out.triangle_faces.clear();
  vertex_tangents.clear();
  // Corners of one vertex with bit-equal tangents share a vertex of the result; the first
  // corner of each distinct tangent makes it, in triangle order.
  std::vector<std::vector<std::pair<std::size_t, int>>> made(m.positions.size());
  auto same = [](const CornerTangent& a, const CornerTangent& b) {
    return a.tangent == b.tangent && a.sign == b.sign;
  };
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (std::size_t k = 0; k < 3; ++k) {
      const int v = m.triangles[t][k];
      const CornerTangent& c = tangents[3 * t + k];
      int id = -1;
      for (const auto& [corner, vertex] : made[std::size_t(v)])
        if (same(tangents[corner], c)) {
          id = vertex;
          break;
        }
      if (id < 0) {
        id = int(out.positions.size());
        made[std::size_t(v)].push_back({3 * t + k, id});
        out.positions.push_back(m.positions[std::size_t(v)]);
        if (!m.normals.empty()) out.normals.push_back(m.normals[std::size_t(v)]);
        if (!m.uvs.empty()) out.uvs.push_back(m.uvs[std::size_t(v)]);
        if (!m.file_tangents.empty()) out.file_tangents.push_back(m.file_tangents[std::size_t(v)]);
        vertex_tangents.emplace_back(c.tangent(0), c.tangent(1), c.tangent(2), c.sign);
      }
      out.triangles[t][k] = id;
    }
  return out;
}

}  // namespace dgtex
