#include "contact/penetration_contact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <omp.h>

#include "base/reductions.hpp"
#include "contact/face_projection.hpp"
#include "contact/penalty_law.hpp"

namespace crater {

namespace {

// Distances equal to this fraction of the depth limit are ties (round-off
// of coordinates is ~1e-16 of them).
constexpr double kTieTolerance = 1e-10;
// Fraction of the master element's depth beyond which a pair is ignored.
constexpr double kDepthFraction = 0.5;


using Candidates = PenetrationContact::FaceCandidates;
using Pair = PenetrationContact::Pair;

// Bounding box, depth limit and element depth of those of `faces` still
// exterior; a face is kept when its box grown by its depth limit plus `grow`
// meets `box` (6 values, lo then hi; null keeps every face).
void collect_candidates(const Domain& domain, const SurfaceFaces& surface, const std::vector<int>& faces,
                        const double* box, double grow, Candidates& c) {
  const NodeArrays& nd = domain.nodes;
  const ElementArrays& el = domain.elements;
  c.faces.clear();
  c.lo.clear();
  c.hi.clear();
  c.depth.clear();
  c.element_depth.clear();
  c.max_extent = c.max_depth = 0.0;
  for (const int face : faces) {
    if (!surface.is_exterior(face)) continue;  // eroded since it was listed
    const int* f = surface.face_nodes(face);
    double lo[3], hi[3];
    const std::vector<double>* coordinate[3] = {&nd.x, &nd.y, &nd.z};
    for (int d = 0; d < 3; ++d) {
      const std::vector<double>& x = *coordinate[d];
      lo[d] = std::min({x[f[0]], x[f[1]], x[f[2]], x[f[3]]});
      hi[d] = std::max({x[f[0]], x[f[1]], x[f[2]], x[f[3]]});
    }
    // Area from the diagonals (exact for a plane quadrilateral).
    const auto [cx, cy, cz] = quad_diagonal_cross(nd.x, nd.y, nd.z, f);
    const double area = 0.5 * std::sqrt(cx * cx + cy * cy + cz * cz);
    if (!(area > 0.0)) continue;
    const double element_depth = el.volume[surface.face_owner(face)] / area;
    const double depth = kDepthFraction * element_depth;
    if (box) {
      bool overlaps = true;
      for (int d = 0; d < 3; ++d)
        overlaps = overlaps && lo[d] - depth - grow <= box[3 + d] && hi[d] + depth + grow >= box[d];
      if (!overlaps) continue;
    }
    c.faces.push_back(face);
    c.lo.insert(c.lo.end(), lo, lo + 3);
    c.hi.insert(c.hi.end(), hi, hi + 3);
    c.depth.push_back(depth);
    c.element_depth.push_back(element_depth);
    c.max_extent = std::max({c.max_extent, hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
    c.max_depth = std::max(c.max_depth, depth);
  }
}

// Counting sort of the candidates by the cell of their box centre. With the
// cell at least half the largest extent plus the largest depth limit, a point
// inside any face's grown box lies in the face's cell or a neighbour.
void bucket_candidates(Candidates& c) {
  const std::size_t count = c.faces.size();
  c.cell = std::max(c.max_extent, 0.5 * c.max_extent + c.max_depth);
  double lo[3] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                  std::numeric_limits<double>::infinity()};
  double hi[3] = {-lo[0], -lo[1], -lo[2]};
  for (std::size_t i = 0; i < count; ++i)
    for (int d = 0; d < 3; ++d) {
      const double centre = 0.5 * (c.lo[3 * i + d] + c.hi[3 * i + d]);
      lo[d] = std::min(lo[d], centre);
      hi[d] = std::max(hi[d], centre);
    }
  if (count == 0 || !(c.cell > 0.0)) {
    c.dims[0] = c.dims[1] = c.dims[2] = 0;
    c.cell_start.assign(1, 0);
    return;
  }
  // Keep the grid to a few cells per face: a long thin cloud of candidates
  // would otherwise make mostly empty cells.
  const double cell_limit = 4.0 * static_cast<double>(count) + 64.0;
  for (;;) {
    double cells = 1.0;
    for (int d = 0; d < 3; ++d) cells *= std::floor((hi[d] - lo[d]) / c.cell) + 1.0;
    if (cells <= cell_limit) break;
    c.cell *= std::cbrt(cells / cell_limit) * 1.01;
  }
  for (int d = 0; d < 3; ++d) {
    c.origin[d] = lo[d];
    c.dims[d] = static_cast<long>(std::floor((hi[d] - lo[d]) / c.cell)) + 1;
  }
  const std::size_t cells = static_cast<std::size_t>(c.dims[0] * c.dims[1] * c.dims[2]);
  c.cell_start.assign(cells + 1, 0);
  c.face_cell.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    long index[3];
    for (int d = 0; d < 3; ++d) {
      const double centre = 0.5 * (c.lo[3 * i + d] + c.hi[3 * i + d]);
      index[d] = std::min(c.dims[d] - 1, static_cast<long>(std::floor((centre - c.origin[d]) / c.cell)));
    }
    const long cell = (index[2] * c.dims[1] + index[1]) * c.dims[0] + index[0];
    c.face_cell[i] = static_cast<int>(cell);
    ++c.cell_start[cell + 1];
  }
  for (std::size_t k = 0; k < cells; ++k) c.cell_start[k + 1] += c.cell_start[k];
  c.cell_faces.resize(count);
  // Fill in candidate order using the starts as cursors, then restore them.
  for (std::size_t i = 0; i < count; ++i) c.cell_faces[c.cell_start[c.face_cell[i]]++] = static_cast<int>(i);
  for (std::size_t k = cells; k > 0; --k) c.cell_start[k] = c.cell_start[k - 1];
  c.cell_start[0] = 0;
}

struct ContactLaw {
  double stiffness_scale, friction, dt;
  double previous_dt;                  // s, the step that brought the nodes to x_n
  long cycle;
  const double* mirror_multiple;       // per node: 2 per mirror plane it lies on
  const std::uint8_t* mirror_planes;   // per node: kFixX/Y/Z of those planes
  // Per slave node, written only by its own slot (distinct nodes: no race).
  double* pressed;                     // m, the penetration the penalty acts on
  double* penetration;                 // m, its geometric penetration then
  long* pressed_cycle;                 // the last cycle it was in contact
};

// A slave in contact last cycle keeps its pair while it stays within
// this multiple of last cycle's penetration, even past the face's depth
// limit: the limit is half the master element's current depth, and a target
// element crushed under the nose gets thinner than the penalty's
// penetration, which would let the nose slip through the layer (measured:
// EROSION_OFF at 1000 m/s, h = 1 mm, lost the nose at 11 mm and flew on at
// 386 m/s). A penetration cannot double in one step of a penalty spring
// with ω Δt < 1, so a pair held this way is the same contact continuing.
constexpr double kContinuingReach = 2.0;

// Normal penalty and regularised Coulomb friction of one slave against the
// face it penetrates, velocities v_{n−1/2}.
void pair_force(const NodeArrays& nd, int slave, const Projection& proj, const ContactLaw& law,
                Pair& pair) {
  bilinear_weights(proj, pair.weight);
  // Masses of the whole problem: a node on a mirror plane carries half (a
  // quarter on the axis) of its full-model mass, and min(m_s, m_f) must pick
  // the same mass in a quarter model as in the full one.
  const double* multiple = law.mirror_multiple;
  double inverse_face_mass = 0.0, v_face[3] = {0, 0, 0};
  for (int a = 0; a < 4; ++a) {
    const int m = pair.master[a];
    const double w = pair.weight[a];
    inverse_face_mass += w * w / (nd.mass[m] * multiple[m]);
    v_face[0] += w * nd.vx[m];
    v_face[1] += w * nd.vy[m];
    v_face[2] += w * nd.vz[m];
  }
  // The face point's effective mass: the mass the penalty spring moves at
  // the projection point (the master node's mass at a corner, 4 × it at the
  // centre of a uniform face).
  const double face_mass = 1.0 / inverse_face_mass;
  const double slave_mass = nd.mass[slave] * multiple[slave];
  // The slave's share of the full-model pair force (1/2 on a mirror plane).
  const double share = 1.0 / multiple[slave];
  const double scale = share * law.stiffness_scale;
  const double* n = proj.normal;
  const double v_rel[3] = {nd.vx[slave] - v_face[0], nd.vy[slave] - v_face[1], nd.vz[slave] - v_face[2]};
  const double v_normal = v_rel[0] * n[0] + v_rel[1] * n[1] + v_rel[2] * n[2];
  // The penalty acts on the penetration the approach explains: it grows by
  // at most twice the closing of the last step (x_{n−1} → x_n moved the node
  // by Δt v_{n−1/2} relative to the face) and never exceeds the geometric
  // one. A face that erosion has just exposed, or a hand-over to a face the
  // node is already deep behind, would otherwise start with k·d at once and
  // release ½ k d² that no motion stored (measured on the coarse penetration
  // scene: 7% of the impact energy created at one erosion front). A node
  // that starts overlapping without approach is thus not pushed until it
  // presses further; as it moves out the pressed depth follows it down.
  const double closing = std::max(0.0, -v_normal) * law.previous_dt;
  const bool continuing = law.pressed_cycle[slave] == law.cycle - 1;
  const double pressed = std::min(pair.penetration, (continuing ? law.pressed[slave] : 0.0) + 2.0 * closing);
  law.pressed[slave] = pressed;
  law.penetration[slave] = pair.penetration;
  law.pressed_cycle[slave] = law.cycle;
  const double normal = penalty_force(scale, std::min(slave_mass, face_mass), law.dt, pressed);
  double f[3] = {normal * n[0], normal * n[1], normal * n[2]};
  double friction = 0.0;
  if (law.friction > 0.0) {
    const double v_t[3] = {v_rel[0] - v_normal * n[0], v_rel[1] - v_normal * n[1], v_rel[2] - v_normal * n[2]};
    const double speed = std::sqrt(v_t[0] * v_t[0] + v_t[1] * v_t[1] + v_t[2] * v_t[2]);
    if (speed > 0.0) {
      // Regularised Coulomb: the force that stops the relative sliding of
      // the two masses in one step, capped by μ·N.
      const double reduced_mass = share * slave_mass * face_mass / (slave_mass + face_mass);
      friction = friction_force(reduced_mass, speed, law.dt, law.friction, normal);
      for (int d = 0; d < 3; ++d) f[d] -= friction * v_t[d] / speed;
      pair.friction_z = -friction * v_t[2] / speed;
    }
  }
  for (int d = 0; d < 3; ++d) pair.force[d] = f[d];
  pair.normal = normal;
  pair.friction = friction;
}

// One slave against the candidate faces of its 27 grid cells. The closest
// face (by |gap|, among those the node projects onto within their depth
// limit) is the surface point nearest the node; the node is in contact when
// it lies behind that face.
void find_pair(const NodeArrays& nd, int slave, const SurfaceFaces& masters, const Candidates& c,
               const ContactLaw& law, const SmoothNormals* smooth, Pair& pair) {
  pair.face = -1;
  if (!nd.active[slave] || c.dims[0] == 0) return;
  const double p[3] = {nd.x[slave], nd.y[slave], nd.z[slave]};
  long index[3];
  for (int d = 0; d < 3; ++d) {
    const double cell = std::floor((p[d] - c.origin[d]) / c.cell);
    if (!(cell >= -1.0 && cell <= static_cast<double>(c.dims[d]))) return;  // outside, or not a number
    index[d] = static_cast<long>(cell);
  }
  const bool continuing = law.pressed_cycle[slave] == law.cycle - 1;
  const double reach = continuing ? kContinuingReach * law.penetration[slave] : 0.0;
  double best = std::numeric_limits<double>::infinity();
  double normal_sum[3] = {0, 0, 0};
  Projection best_projection;
  int best_candidate = -1;
  for (long k = std::max(0L, index[2] - 1); k <= std::min(c.dims[2] - 1, index[2] + 1); ++k)
    for (long j = std::max(0L, index[1] - 1); j <= std::min(c.dims[1] - 1, index[1] + 1); ++j)
      for (long i = std::max(0L, index[0] - 1); i <= std::min(c.dims[0] - 1, index[0] + 1); ++i) {
        const long cell = (k * c.dims[1] + j) * c.dims[0] + i;
        for (int s = c.cell_start[cell]; s < c.cell_start[cell + 1]; ++s) {
          const int candidate = c.cell_faces[s];
          const double depth = std::max(c.depth[candidate], reach);
          bool inside = true;
          for (int d = 0; d < 3; ++d)
            inside = inside && p[d] >= c.lo[3 * candidate + d] - depth && p[d] <= c.hi[3 * candidate + d] + depth;
          if (!inside) continue;
          const int* f = masters.face_nodes(c.faces[candidate]);
          double x[4][3];
          gather_face_corners(nd, f, x);
          Projection proj;
          if (!project_on_face(p, x, proj)) continue;
          const double distance = std::abs(proj.gap);
          if (distance > depth) continue;
          // The push's direction: the smooth normal there on a curved master.
          double push[3] = {proj.normal[0], proj.normal[1], proj.normal[2]};
          if (smooth) smooth->normal_at(c.faces[candidate], proj, push);
          // Faces meeting at an edge or corner the node projects onto tie:
          // their normals are averaged, so the push does not depend on which
          // was found first (and a mirror image of the mesh gets the mirror
          // image of the force).
          const double tie = kTieTolerance * depth;
          if (distance < best - tie) {
            best = distance;
            best_projection = proj;
            best_candidate = candidate;
            for (int d = 0; d < 3; ++d) normal_sum[d] = push[d];
          } else if (distance <= best + tie && (proj.gap < 0.0) == (best_projection.gap < 0.0)) {
            for (int d = 0; d < 3; ++d) normal_sum[d] += push[d];
          }
        }
      }
  // The nearest face decides inside or out: a node on the slider's bottom
  // face is also 0.2 mm "behind" its side face, but it is on the surface.
  if (best_candidate < 0 || !(best_projection.gap < 0.0)) return;
  // A node on a mirror plane is pushed within it: the face it projects onto
  // meets its mirror image at the plane, and the two normals average to one
  // without the plane-normal component.
  const std::uint8_t planes = law.mirror_planes[slave];
  for (int d = 0; d < 3; ++d)
    if (planes & (1 << d)) normal_sum[d] = 0.0;
  const double length = std::sqrt(normal_sum[0] * normal_sum[0] + normal_sum[1] * normal_sum[1] +
                                  normal_sum[2] * normal_sum[2]);
  if (!(length > 0.0)) return;
  for (int d = 0; d < 3; ++d) best_projection.normal[d] = normal_sum[d] / length;
  const int face = c.faces[best_candidate];
  pair.face = face;
  const int* f = masters.face_nodes(face);
  for (int a = 0; a < 4; ++a) pair.master[a] = f[a];
  pair.penetration = best;
  pair.ratio = best / c.element_depth[best_candidate];
  pair_force(nd, slave, best_projection, law, pair);
}

void find_pairs(const NodeArrays& nd, const std::vector<int>& slaves, const SurfaceFaces& masters,
                const Candidates& c, const ContactLaw& law, const SmoothNormals* smooth, long parallel_threshold,
                std::vector<Pair>& pairs) {
  const long count = static_cast<long>(slaves.size());
  pairs.resize(slaves.size());  // capacity reserved for the whole surface
#pragma omp parallel for schedule(static) if (count > parallel_threshold)
  for (long s = 0; s < count; ++s) find_pair(nd, slaves[s], masters, c, law, smooth, pairs[s]);
}

// Flags the projectile's nodes on its nose (from its tip at the start, the
// foremost point along its axis, to the shoulder of a curved nose, or the
// leading face of a flat one, within a millionth of its length): the nose of
// the budget. Along the axis, so that a tilted projectile's nose is its nose.
void mark_leading_face(const Domain& domain, const Body& projectile, std::vector<std::uint8_t>& nose) {
  const NodeArrays& nd = domain.nodes;
  nose.assign(nd.size(), 0);
  const double* a = projectile.axis;
  auto ahead = [&](std::size_t n) { return nd.x[n] * a[0] + nd.y[n] * a[1] + nd.z[n] * a[2]; };
  double front = -std::numeric_limits<double>::infinity();
  for (std::size_t n = projectile.first_node; n < projectile.last_node; ++n) front = std::max(front, ahead(n));
  const double tolerance = 1e-6 * projectile.initial_length;
  for (std::size_t n = projectile.first_node; n < projectile.last_node; ++n)
    nose[n] = ahead(n) >= front - projectile.nose_length - tolerance ? 1 : 0;
}

}  // namespace

PenetrationContact::PenetrationContact(const Domain& domain, int projectile_body, int target_body,
                                       double friction)
    : projectile_body_(projectile_body), target_body_(target_body), friction_(friction) {
  const Body& projectile = domain.bodies.at(static_cast<std::size_t>(projectile_body));
  const Body& target = domain.bodies.at(static_cast<std::size_t>(target_body));
  projectile_.build(domain, projectile);
  target_.build(domain, target);
  // Everything the cycle uses is sized here for the largest it can become
  // (every node of a body on its surface), so the cycle never allocates
  // except for the candidate grids, which reach their size in the first
  // cycles of contact.
  const std::size_t projectile_nodes = projectile.last_node - projectile.first_node;
  const std::size_t target_nodes = target.last_node - target.first_node;
  projectile_slaves_.reserve(projectile_nodes);
  projectile_pairs_.reserve(projectile_nodes);
  target_slaves_.reserve(target_nodes);
  target_pairs_.reserve(target_nodes);
  const std::size_t nodes = domain.nodes.size();
  std::vector<std::uint8_t>& planes = mirror_planes_;
  planes.assign(nodes, 0);
  for (const SurfaceFaces* surface : {&projectile_, &target_}) {
    for (std::size_t f = 0; f < surface->face_count(); ++f) {
      const std::uint8_t direction = surface->mirror_direction(static_cast<int>(f));
      for (const int node : surface->face_key(static_cast<int>(f))) planes[node] |= direction;
    }
  }
  mirror_multiple_.assign(nodes, 1.0);
  for (std::size_t n = 0; n < nodes; ++n) {
    for (const std::uint8_t bit : {kFixX, kFixY, kFixZ})
      if (planes[n] & bit) mirror_multiple_[n] *= 2.0;
  }
  projectile_normals_.build(projectile_, nodes, mirror_planes_.data());
  mark_leading_face(domain, projectile, nose_);
  pressed_.assign(nodes, 0.0);
  penetration_.assign(nodes, 0.0);
  pressed_cycle_.assign(nodes, -2);
  force_x_.assign(nodes, 0.0);
  force_y_.assign(nodes, 0.0);
  force_z_.assign(nodes, 0.0);
  touched_flag_.assign(nodes, 0);
  work_.assign(nodes, 0.0);
  touched_.reserve(nodes);
  touched_velocity_.reserve(3 * nodes);
}

namespace {
// Whether a node lies in the box (lo x, y, z, hi x, y, z) grown by margin.
bool within_box(const NodeArrays& nd, int node, const double* box, double margin) {
  return !(nd.x[node] < box[0] - margin || nd.x[node] > box[3] + margin || nd.y[node] < box[1] - margin ||
           nd.y[node] > box[4] + margin || nd.z[node] < box[2] - margin || nd.z[node] > box[5] + margin);
}
}  // namespace

// Largest speed among the nodes of the projectile's surface and of the
// target's neighbourhood lists, m/s.
double PenetrationContact::neighbourhood_speed(const NodeArrays& nd) const {
  auto speed = [&](int n) { return nd.vx[n] * nd.vx[n] + nd.vy[n] * nd.vy[n] + nd.vz[n] * nd.vz[n]; };
  double projectile = 0.0, target = 0.0;
  for (const int n : projectile_slaves_) projectile = std::max(projectile, speed(n));
  for (const int face : neighbourhood_faces_) {
    if (!target_.is_exterior(face)) continue;
    const int* f = target_.face_nodes(face);
    for (int a = 0; a < 4; ++a) target = std::max(target, speed(f[a]));
  }
  for (const int n : neighbourhood_nodes_) target = std::max(target, speed(n));
  return std::sqrt(projectile) + std::sqrt(target);
}

// The target's neighbourhood: exterior faces and surface nodes within the
// allowance of the projectile's box (plus each face's depth limit): a full
// pass over the target's surface, run only when the relative travel since
// the last one may have used up the allowance.
void PenetrationContact::refresh_neighbourhood(const Domain& domain, const double* box) {
  const NodeArrays& nd = domain.nodes;
  collect_candidates(domain, target_, target_.exterior_faces(), box, allowance_, target_candidates_);
  neighbourhood_faces_.assign(target_candidates_.faces.begin(), target_candidates_.faces.end());
  const double margin = projectile_candidates_.max_depth + allowance_;
  neighbourhood_nodes_.clear();
  for (const int node : target_.surface_nodes()) {
    if (!within_box(nd, node, box, margin)) continue;
    neighbourhood_nodes_.push_back(node);
  }
  // The target's interior nodes there (see search), ascending.
  neighbourhood_interior_.clear();
  const Body& body = domain.bodies[static_cast<std::size_t>(target_body_)];
  for (std::size_t n = body.first_node; n < body.last_node; ++n) {
    const int node = static_cast<int>(n);
    if (!nd.active[node] || target_.on_surface(node) || !within_box(nd, node, box, margin)) continue;
    neighbourhood_interior_.push_back(node);
  }
  target_.clear_exposed();
  travel_ = 0.0;
  neighbourhood_valid_ = true;
  ++stats_.neighbourhood_searches;
}

void PenetrationContact::search(const Domain& domain, double previous_dt) {
  const NodeArrays& nd = domain.nodes;
  // The projectile: all its faces and surface nodes.
  collect_candidates(domain, projectile_, projectile_.exterior_faces(), nullptr, 0.0, projectile_candidates_);
  bucket_candidates(projectile_candidates_);
  projectile_normals_.update(nd, projectile_);
  projectile_slaves_.clear();
  double box[6] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const int node : projectile_.surface_nodes()) {
    if (!nd.active[node]) continue;
    projectile_slaves_.push_back(node);
    const double p[3] = {nd.x[node], nd.y[node], nd.z[node]};
    for (int d = 0; d < 3; ++d) {
      box[d] = std::min(box[d], p[d]);
      box[3 + d] = std::max(box[3 + d], p[d]);
    }
  }

  // The target's neighbourhood lists hold everything that can come within
  // reach until the projectile and the target have closed by `allowance_`
  // (two projectile faces): the travel since they were built is bounded by
  // Σ Δt (largest projectile speed + largest target speed in them), the
  // target outside them being slower than the material the projectile
  // pushes. Faces and nodes that erosion exposes join them at once.
  if (neighbourhood_valid_) travel_ += previous_dt * neighbourhood_speed(nd);
  neighbourhood_faces_.insert(neighbourhood_faces_.end(), target_.exposed_faces().begin(),
                              target_.exposed_faces().end());
  neighbourhood_nodes_.insert(neighbourhood_nodes_.end(), target_.exposed_nodes().begin(),
                              target_.exposed_nodes().end());
  target_.clear_exposed();
  projectile_.clear_exposed();  // the projectile's faces are all taken every cycle
  if (!neighbourhood_valid_ || !(travel_ < allowance_)) {
    allowance_ = neighbourhood_allowance_ * projectile_candidates_.max_extent;
    refresh_neighbourhood(domain, box);
  }

  // This cycle's candidates: the target faces whose box grown by their own
  // depth limit meets the projectile's box, the target nodes within the
  // projectile faces' depth limit of it.
  collect_candidates(domain, target_, neighbourhood_faces_, box, 0.0, target_candidates_);
  bucket_candidates(target_candidates_);
  const double margin = projectile_candidates_.max_depth;
  target_slaves_.clear();
  for (const int node : neighbourhood_nodes_) {
    if (!nd.active[node] || !target_.on_surface(node) || !within_box(nd, node, box, margin)) continue;
    target_slaves_.push_back(node);
  }
  // Interior target nodes too, after the surface ones: a nose that has
  // pressed through a crushed surface layer meets nodes that are on no
  // exterior face, and a surface-only contact lets them pass into it
  // (measured: EROSION_OFF at 1400 m/s, 0.75 mm, subcycled: from 50 µs
  // nothing pushed on the nose, which coasted on at 280 m/s). Before a breach
  // none of them lies behind a projectile face, so they add no pair; one
  // that erosion exposes is a surface node and comes with the others.
  for (const int node : neighbourhood_interior_) {
    if (!nd.active[node] || target_.on_surface(node) || !within_box(nd, node, box, margin)) continue;
    target_slaves_.push_back(node);
  }
}

// The pair's axial force on the projectile into this cycle's tally: on a
// projectile slave node the pair's force, on a projectile face minus it,
// shared between nose and shank by the weights of the face's nodes.
void PenetrationContact::tally_axial_force(int slave, const Pair& pair, bool projectile_slave) {
  const double normal_z = pair.force[2] - pair.friction_z;
  double nose_share = 0.0, sign = 1.0;
  if (projectile_slave) {
    nose_share = nose_[slave];
  } else {
    sign = -1.0;
    for (int a = 0; a < 4; ++a) nose_share += pair.weight[a] * nose_[pair.master[a]];
  }
  cycle_force_.nose += sign * nose_share * normal_z;
  cycle_force_.shank += sign * (1.0 - nose_share) * normal_z;
  cycle_force_.friction += sign * pair.friction_z;
}

void PenetrationContact::scatter(const std::vector<int>& slaves, const std::vector<Pair>& pairs,
                                 bool projectile_slaves) {
  auto add = [&](int node, double scale, const double* f) {
    if (!touched_flag_[node]) {
      touched_flag_[node] = 1;
      touched_.push_back(node);
    }
    force_x_[node] += scale * f[0];
    force_y_[node] += scale * f[1];
    force_z_[node] += scale * f[2];
  };
  for (std::size_t s = 0; s < slaves.size(); ++s) {
    const Pair& pair = pairs[s];
    if (pair.face < 0) continue;
    add(slaves[s], 1.0, pair.force);
    for (int a = 0; a < 4; ++a) add(pair.master[a], -pair.weight[a], pair.force);
    stats_.max_penetration = std::max(stats_.max_penetration, pair.penetration);
    stats_.max_penetration_ratio = std::max(stats_.max_penetration_ratio, pair.ratio);
    stats_.normal_force += pair.normal;
    stats_.friction_force += pair.friction;
    tally_axial_force(slaves[s], pair, projectile_slaves);
  }
}

void PenetrationContact::add_forces(State& state) {
  const double start = omp_get_wtime();
  NodeArrays& nd = state.domain.nodes;
  const Clock& clock = state.clock;
  search(state.domain, clock.previous_dt);
  ++cycle_;
  // The stiffness is taken at the run's first step (see RigidWall): a
  // stiffness that followed the shrinking step would load softly and
  // unload stiffly, pumping energy in.
  const ContactLaw law{stiffness_scale_,        friction_,           clock.initial_dt,
                       clock.previous_dt,       cycle_,              mirror_multiple_.data(),
                       mirror_planes_.data(),   pressed_.data(),     penetration_.data(),
                       pressed_cycle_.data()};
  find_pairs(nd, projectile_slaves_, target_, target_candidates_, law, nullptr, parallel_threshold_,
             projectile_pairs_);
  find_pairs(nd, target_slaves_, projectile_, projectile_candidates_, law, &projectile_normals_,
             parallel_threshold_, target_pairs_);

  stats_.max_penetration = stats_.max_penetration_ratio = 0.0;
  stats_.normal_force = stats_.friction_force = 0.0;
  cycle_force_ = {};
  scatter(projectile_slaves_, projectile_pairs_, true);
  scatter(target_slaves_, target_pairs_, false);
  touched_velocity_.resize(3 * touched_.size());  // capacity reserved for every node
  for (std::size_t t = 0; t < touched_.size(); ++t) {
    const int node = touched_[t];
    nd.fx[node] += force_x_[node];
    nd.fy[node] += force_y_[node];
    nd.fz[node] += force_z_[node];
    touched_velocity_[3 * t] = nd.vx[node];
    touched_velocity_[3 * t + 1] = nd.vy[node];
    touched_velocity_[3 * t + 2] = nd.vz[node];
  }
  auto count = [](const std::vector<Pair>& pairs) {
    std::size_t n = 0;
    for (const Pair& p : pairs) n += p.face >= 0 ? 1 : 0;
    return n;
  };
  stats_.projectile_pairs = count(projectile_pairs_);
  stats_.target_pairs = count(target_pairs_);
  stats_.active_pairs = stats_.projectile_pairs + stats_.target_pairs;
  stats_.candidate_faces = target_candidates_.faces.size();
  stats_.neighbourhood_faces = neighbourhood_faces_.size();
  stats_.candidate_target_nodes = target_slaves_.size();
  stats_.surface_faces = projectile_.exterior_faces().size() + target_.exterior_faces().size();
  time_ += omp_get_wtime() - start;
}

// −f·v̄·Δt per node with v̄ the mean of v_{n−1/2} and v_{n+1/2} and Δt the
// velocity step the force acted over: exactly the kinetic energy the force
// put into the node, ½m(v_{n+1/2}² − v_{n−1/2}²) for a node on its own. The
// one-sided −f·v_{n+1/2}·Δt is a left Riemann sum of ∫f·dx: for a soft penalty
// spring (ω Δt ≈ 0.3–0.6) it books far less on loading than it returns on
// unloading, leaving tens of percent of the impact energy unaccounted.
StepFailure PenetrationContact::after_velocity(State& state) {
  const double start = omp_get_wtime();
  const NodeArrays& nd = state.domain.nodes;
  const double velocity_dt = state.clock.dt_velocity;
  for (std::size_t t = 0; t < touched_.size(); ++t) {
    const int node = touched_[t];
    const double f[3] = {force_x_[node], force_y_[node], force_z_[node]};
    work_[node] -= leapfrog_work(f, &touched_velocity_[3 * t], nd.vx[node], nd.vy[node], nd.vz[node], velocity_dt);
    force_x_[node] = force_y_[node] = force_z_[node] = 0.0;
    touched_flag_[node] = 0;
  }
  touched_.clear();
  impulse_.nose += velocity_dt * cycle_force_.nose;
  impulse_.shank += velocity_dt * cycle_force_.shank;
  impulse_.friction += velocity_dt * cycle_force_.friction;
  time_ += omp_get_wtime() - start;
  return {};
}

void PenetrationContact::persist(Archive& a) {
  projectile_.persist(a);
  target_.persist(a);
  a(stats_, neighbourhood_faces_, neighbourhood_nodes_, neighbourhood_interior_, neighbourhood_valid_, travel_,
    allowance_);
  a(pressed_, penetration_, pressed_cycle_, cycle_, work_, time_, cycle_force_, impulse_);
}

EnergyTerms PenetrationContact::energies() const {
  EnergyTerms e;
  e.contact = block_sum(work_.size(), [&](std::size_t i) { return work_[i]; }, partials_);
  return e;
}

void PenetrationContact::on_element_eroded(const Domain& domain, std::size_t element) {
  // The exposed faces reach the neighbourhood lists through
  // target_.exposed_faces() at the next search.
  (void)domain;
  if (!target_.remove_element(element)) projectile_.remove_element(element);
  stats_.surface_faces = projectile_.exterior_faces().size() + target_.exterior_faces().size();
}

}  // namespace crater
