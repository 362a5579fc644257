#pragma once
// The one projection of a point onto a contact face: the closest point of
// the bilinear quadrilateral, its parameters (ξ, η), the signed gap along
// the face's normal there and the corner weights. The node-to-segment
// contact and the particle contact both use it.

namespace crater {

struct Projection {
  double xi = 0.0, eta = 0.0;
  double gap = 0.0;  // m, (p − x(ξ,η))·n, negative inside
  double normal[3] = {0, 0, 0};
};

// The corners q of a face from the node arrays, as project_on_face takes them.
template <class Nodes>
inline void gather_face_corners(const Nodes& nd, const int* q, double (&x)[4][3]) {
  for (int a = 0; a < 4; ++a) {
    x[a][0] = nd.x[q[a]];
    x[a][1] = nd.y[q[a]];
    x[a][2] = nd.z[q[a]];
  }
}

// Closest point of the bilinear face x (corners counter-clockwise seen from
// outside, so n points out) to p, by Newton from the centre (its step is
// exact on a parallelogram, capped at half the square). Returns false when it
// does not settle, or settles off the face's parametric square (beyond a
// small tolerance; within it the point is clamped onto the square).
bool project_on_face(const double p[3], const double x[4][3], Projection& out);

// The closest point of the face's boundary (its four straight edges) to p,
// for a point whose projection falls off the face: past a convex edge a
// point near the surface projects onto neither face, and without this it
// would feel no contact there until it met the next face already deep.
// Sets (ξ, η) on the edge, the gap to the distance and the normal from the
// edge point to p. False when p lies on the inner side of the face (the
// mean plane's normal `outward`, pointing out) or on the edge itself.
bool project_on_boundary(const double p[3], const double x[4][3], const double outward[3], Projection& out);

// The bilinear shape functions at the projection: the share of each corner.
inline void bilinear_weights(const Projection& proj, double (&w)[4]) {
  const double xi = proj.xi, eta = proj.eta;
  w[0] = 0.25 * (1 - xi) * (1 - eta);
  w[1] = 0.25 * (1 + xi) * (1 - eta);
  w[2] = 0.25 * (1 + xi) * (1 + eta);
  w[3] = 0.25 * (1 - xi) * (1 + eta);
}

}  // namespace crater
