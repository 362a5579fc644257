#include "contact/surface_faces.hpp"

#include <algorithm>
#include <cmath>

#include "state/domain.hpp"

namespace crater {

namespace {

struct FaceEntry {
  std::array<int, 4> key;
  int element;
  int local;
};

// A face whose four nodes are all held normal to one of the model's
// symmetry planes and lie in it: a mirror, not a contact surface. Returns
// the plane's normal direction (kFixX, kFixY) or 0.
std::uint8_t plane_direction(const Domain& domain, const int* face, double tolerance) {
  const NodeArrays& nodes = domain.nodes;
  const std::uint8_t held = domain.symmetry.constraint_bits() & nodes.constraint[face[0]] &
                            nodes.constraint[face[1]] & nodes.constraint[face[2]] & nodes.constraint[face[3]];
  const std::vector<double>* coordinate[2] = {&nodes.x, &nodes.y};
  const std::uint8_t bit[2] = {kFixX, kFixY};
  for (int d = 0; d < 2; ++d) {
    if (!(held & bit[d])) continue;
    const std::vector<double>& c = *coordinate[d];
    const double lo = std::min({c[face[0]], c[face[1]], c[face[2]], c[face[3]]});
    const double hi = std::max({c[face[0]], c[face[1]], c[face[2]], c[face[3]]});
    if (hi - lo <= tolerance) return bit[d];
  }
  return 0;
}

}  // namespace

void SurfaceFaces::build(const Domain& domain, const Body& body) {
  built_ = false;
  const NodeArrays& nodes = domain.nodes;
  const ElementArrays& el = domain.elements;
  first_element_ = body.first_element;
  last_element_ = body.last_element;
  first_node_ = static_cast<int>(body.first_node);
  last_node_ = static_cast<int>(body.last_node);
  const std::size_t count = last_element_ - first_element_;
  connectivity_.assign(el.connectivity.begin() + 8 * first_element_,
                       el.connectivity.begin() + 8 * last_element_);
  element_alive_.assign(el.alive.begin() + first_element_, el.alive.begin() + last_element_);

  std::vector<FaceEntry> entries;
  entries.reserve(6 * count);
  for (std::size_t e = 0; e < count; ++e) {
    for (int f = 0; f < 6; ++f) {
      FaceEntry entry{{}, static_cast<int>(e), f};
      for (int i = 0; i < 4; ++i) entry.key[i] = connectivity_[8 * e + kHexFaceCorners[f][i]];
      std::sort(entry.key.begin(), entry.key.end());
      entries.push_back(entry);
    }
  }
  std::sort(entries.begin(), entries.end(), [](const FaceEntry& a, const FaceEntry& b) {
    return a.key != b.key ? a.key < b.key : a.element < b.element;
  });

  keys_.clear();
  owner_element_.clear();
  owner_local_.clear();
  element_faces_.assign(6 * count, -1);
  for (const FaceEntry& entry : entries) {
    if (keys_.empty() || keys_.back() != entry.key) {
      keys_.push_back(entry.key);
      owner_element_.insert(owner_element_.end(), {-1, -1});
      owner_local_.insert(owner_local_.end(), {-1, -1});
    }
    const int face = static_cast<int>(keys_.size()) - 1;
    // A conforming hexahedral mesh shares a face between at most two
    // elements; a third owner would be a broken mesh.
    const int slot = owner_element_[2 * face] < 0 ? 0 : 1;
    owner_element_[2 * face + slot] = entry.element;
    owner_local_[2 * face + slot] = static_cast<std::int8_t>(entry.local);
    element_faces_[6 * entry.element + entry.local] = face;
  }

  const std::size_t faces = keys_.size();
  live_owners_.assign(faces, 0);
  mirror_.assign(faces, 0);
  live_owner_element_.assign(faces, -1);
  face_nodes_.assign(4 * faces, -1);
  exterior_.clear();
  exterior_.reserve(faces);  // erosion appends without reallocating
  exterior_position_.assign(faces, -1);
  node_face_count_.assign(static_cast<std::size_t>(last_node_ - first_node_), 0);
  surface_nodes_.clear();
  surface_nodes_.reserve(node_face_count_.size());
  surface_position_.assign(node_face_count_.size(), -1);

  double extent = 0.0;
  for (int n = first_node_; n < last_node_; ++n)
    extent = std::max({extent, std::abs(nodes.x[n]), std::abs(nodes.y[n]), std::abs(nodes.z[n])});
  const double tolerance = 1e-9 * extent;
  for (std::size_t f = 0; f < faces; ++f) {
    for (int slot = 0; slot < 2; ++slot) {
      const int e = owner_element_[2 * f + slot];
      if (e >= 0 && element_alive_[e]) ++live_owners_[f];
    }
    const int face = static_cast<int>(f);
    mirror_[f] = plane_direction(domain, keys_[f].data(), tolerance);
    if (live_owners_[f] == 1) add_exterior(face);
  }
  exposed_faces_.clear();
  exposed_nodes_.clear();
  built_ = true;
}

int SurfaceFaces::find_face(std::array<int, 4> nodes) const {
  std::sort(nodes.begin(), nodes.end());
  const auto it = std::lower_bound(keys_.begin(), keys_.end(), nodes);
  return it != keys_.end() && *it == nodes ? static_cast<int>(it - keys_.begin()) : -1;
}

void SurfaceFaces::set_live_owner(int face) {
  for (int slot = 0; slot < 2; ++slot) {
    const int e = owner_element_[2 * face + slot];
    if (e < 0 || !element_alive_[e]) continue;
    live_owner_element_[face] = e + static_cast<int>(first_element_);
    const int local = owner_local_[2 * face + slot];
    for (int i = 0; i < 4; ++i)
      face_nodes_[4 * face + i] = connectivity_[8 * e + kHexFaceCorners[local][i]];
    return;
  }
}

void SurfaceFaces::add_exterior(int face) {
  set_live_owner(face);
  if (mirror_[face]) return;
  exterior_position_[face] = static_cast<int>(exterior_.size());
  exterior_.push_back(face);
  if (built_) exposed_faces_.push_back(face);
  for (int i = 0; i < 4; ++i) {
    const int node = face_nodes_[4 * face + i];
    if (node_face_count_[node - first_node_]++ == 0) add_surface_node(node);
  }
}

void SurfaceFaces::remove_exterior(int face) {
  const int position = exterior_position_[face];
  if (position < 0) return;  // a mirror face
  exterior_[position] = exterior_.back();
  exterior_position_[exterior_[position]] = position;
  exterior_.pop_back();
  exterior_position_[face] = -1;
  for (int i = 0; i < 4; ++i) {
    const int node = face_nodes_[4 * face + i];
    if (--node_face_count_[node - first_node_] == 0) remove_surface_node(node);
  }
}

void SurfaceFaces::add_surface_node(int node) {
  surface_position_[node - first_node_] = static_cast<int>(surface_nodes_.size());
  surface_nodes_.push_back(node);
  if (built_) exposed_nodes_.push_back(node);
}

void SurfaceFaces::remove_surface_node(int node) {
  const int position = surface_position_[node - first_node_];
  surface_nodes_[position] = surface_nodes_.back();
  surface_position_[surface_nodes_[position] - first_node_] = position;
  surface_nodes_.pop_back();
  surface_position_[node - first_node_] = -1;
}

bool SurfaceFaces::remove_element(std::size_t element) {
  if (element < first_element_ || element >= last_element_) return false;
  const std::size_t e = element - first_element_;
  if (!element_alive_[e]) return false;
  element_alive_[e] = 0;
  for (int f = 0; f < 6; ++f) {
    const int face = element_faces_[6 * e + f];
    const int owners = --live_owners_[face];
    if (owners == 1) {
      add_exterior(face);  // the eroded element covered it
    } else if (owners == 0) {
      remove_exterior(face);
      live_owner_element_[face] = -1;
    }
  }
  return true;
}

}  // namespace crater
