#pragma once
// The face table of one body: every quadrilateral face of its hexahedra,
// keyed by the sorted node quadruple, with the number of live elements
// that own it. A face with exactly one live owner is exterior (DESIGN
// §3.4): when an element erodes, its faces lose an owner, so the faces it
// covered become exterior and its own exterior faces leave the surface.
//
// The exterior faces a contact may touch and the nodes on them are kept as
// lists that change only on erosion, in the order the erosions arrive, so
// the per-cycle loops never rebuild them. Faces lying on a mirror plane
// (all four nodes held in the same direction and coplanar across it: the
// quarter model's x = 0 and y = 0) are boundary conditions, not surfaces,
// and are never listed.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "base/archive.hpp"
#include "mesh/hex_faces.hpp"

namespace crater {

struct Body;
struct Domain;

class SurfaceFaces {
 public:
  SurfaceFaces() = default;
  // All faces of the body's elements; elements already dead own nothing.
  void build(const Domain& domain, const Body& body);

  // What erosion changes (the rest is fixed by the mesh), for checkpoints.
  void persist(Archive& a) {
    a(element_alive_, live_owners_, live_owner_element_, face_nodes_, exterior_, exterior_position_);
    a(node_face_count_, surface_nodes_, surface_position_, exposed_faces_, exposed_nodes_);
  }

  // An element of this body has eroded (its alive flag already cleared or
  // not: the table counts owners itself). Returns false for an element of
  // another body or one already removed.
  bool remove_element(std::size_t element);

  std::size_t face_count() const { return live_owners_.size(); }
  // Face id of the quadruple (any order), or -1.
  int find_face(std::array<int, 4> nodes) const;
  int live_owners(int face) const { return live_owners_[face]; }
  bool is_exterior(int face) const { return exterior_position_[face] >= 0; }
  // kFixX or kFixY: the normal of the symmetry plane the face lies in
  // (0 for any other face); the face's nodes in key order.
  std::uint8_t mirror_direction(int face) const { return mirror_[face]; }
  const std::array<int, 4>& face_key(int face) const { return keys_[face]; }

  // Exterior contact faces (mirror faces excluded), their oriented nodes
  // (outward normal by x_ξ × x_η) and the live element behind each.
  const std::vector<int>& exterior_faces() const { return exterior_; }
  const int* face_nodes(int face) const { return &face_nodes_[4 * face]; }
  int face_owner(int face) const { return live_owner_element_[face]; }
  // Nodes on at least one exterior contact face.
  const std::vector<int>& surface_nodes() const { return surface_nodes_; }
  bool on_surface(int node) const {
    return node >= first_node_ && node < last_node_ && node_face_count_[node - first_node_] > 0;
  }
  // Faces made exterior and nodes that joined the surface through erosion
  // since the last clear_exposed(): what a contact's neighbourhood lists
  // must take in without a full search.
  const std::vector<int>& exposed_faces() const { return exposed_faces_; }
  const std::vector<int>& exposed_nodes() const { return exposed_nodes_; }
  void clear_exposed() {
    exposed_faces_.clear();
    exposed_nodes_.clear();
  }

 private:
  void set_live_owner(int face);
  void add_exterior(int face);
  void remove_exterior(int face);
  void add_surface_node(int node);
  void remove_surface_node(int node);

  std::size_t first_element_ = 0, last_element_ = 0;
  int first_node_ = 0, last_node_ = 0;
  std::vector<int> connectivity_;  // the body's connectivity (8 per element), global node ids
  std::vector<std::uint8_t> element_alive_;
  // Per face, in sorted-key order.
  std::vector<std::array<int, 4>> keys_;
  std::vector<int> owner_element_;           // 2 per face (-1: none)
  std::vector<std::int8_t> owner_local_;     // 2 per face: local face 0..5
  std::vector<std::uint8_t> live_owners_;
  std::vector<std::uint8_t> mirror_;          // direction of a mirror face's plane normal
  std::vector<int> live_owner_element_;      // the live owner of an exterior face
  std::vector<int> face_nodes_;              // 4 per face, oriented from the live owner
  std::vector<int> element_faces_;           // 6 per element
  std::vector<int> exterior_, exterior_position_;
  std::vector<int> node_face_count_, surface_nodes_, surface_position_;
  std::vector<int> exposed_faces_, exposed_nodes_;
  bool built_ = false;
};

}  // namespace crater
