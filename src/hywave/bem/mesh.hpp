// Fixed boundary mesh of the lower (potential-flow) region of the hybrid MPS-BEM tank.
//
// The lower region is the rectangle 0 <= x <= Lx, -h <= z <= -d (Sueyoshi, Kihara & Kashiwagi,
// "Numerical simulation using particle and boundary element method for highly nonlinear
// interaction problems between waves and floating body", Fig. 1: region Omega^B below the
// interface Gamma at z = -d). Its boundary is cut into straight elements. Each element runs from
// p0 to p1 in the counter-clockwise sense around the region (fluid on the left), so its outward
// unit normal is the tangent turned clockwise: n = (t.z, -t.x).
#pragma once
#include <cstdint>
#include <vector>

#include "hywave/geometry/vec2.hpp"

namespace hywave::bem {

/// Which part of the lower-region boundary an element belongs to.
enum class Tag : std::uint8_t {
  Interface = 0,  ///< z = -d, Dirichlet (phi from the particle region), outward normal +z
  LeftWall = 1,   ///< x = 0, Neumann (wave-maker side), outward normal -x
  RightWall = 2,  ///< x = Lx, Neumann, outward normal +x
  Bottom = 3,     ///< z = -h, Neumann, outward normal -z
};

const char* tag_name(Tag t);

/// One straight boundary element.
struct Element {
  Vec2 p0;        ///< start point (counter-clockwise order)
  Vec2 p1;        ///< end point
  Vec2 midpoint;  ///< (p0 + p1) / 2: the collocation point of a constant element
  Vec2 tangent;   ///< unit vector p0 -> p1
  Vec2 normal;    ///< outward unit normal of the lower region, (tangent.z, -tangent.x)
  double length = 0.0;
  Tag tag = Tag::Interface;
};

/// A closed polygonal boundary made of straight elements.
class BoundaryMesh {
 public:
  BoundaryMesh() = default;

  /// Appends the element p0 -> p1 (p0 != p1); the fluid must lie to its left.
  void add_element(Vec2 p0, Vec2 p1, Tag tag);

  std::size_t size() const { return elements_.size(); }
  const Element& operator[](std::size_t i) const { return elements_[i]; }
  const std::vector<Element>& elements() const { return elements_; }

  /// Indices of the elements with tag t, in the order they were added.
  std::vector<int> indices(Tag t) const;
  /// Number of elements with tag t.
  int count(Tag t) const;

  /// Sum of element lengths.
  double perimeter() const;
  /// Largest element length (the "h" of convergence studies).
  double max_length() const;

 private:
  std::vector<Element> elements_;
};

/// Optional grading of the rectangular lower-region mesh (geometric progressions).
struct MeshGrading {
  /// Vertical walls: (length of the element at the bottom) / (length at the interface).
  /// 1 = uniform; > 1 clusters elements towards the interface where the flow varies most.
  double vertical_ratio = 1.0;
  /// Bottom: (length of the central element) / (length of the end elements), symmetric.
  /// 1 = uniform; > 1 clusters elements towards the bottom corners.
  double bottom_ratio = 1.0;
};

/// Builds the boundary of 0 <= x <= lx, -h <= z <= -d.
///
/// Element order in the returned mesh (each element itself oriented counter-clockwise):
///   1. Interface, n_interface uniform elements, ordered by INCREASING midpoint x;
///   2. LeftWall, n_vertical elements from z = -d down to z = -h;
///   3. Bottom, n_bottom elements from x = 0 to x = lx;
///   4. RightWall, n_vertical elements from z = -h up to z = -d.
/// n_bottom <= 0 picks it automatically: the bottom spacing is twice the interface spacing
/// (ceil(n_interface / 2) elements; the field decays with depth). Throws std::invalid_argument on
/// a bad geometry (lx <= 0, h <= d, d < 0) or element count < 1.
BoundaryMesh rectangular_lower_region(double lx, double h, double d, int n_interface,
                                      int n_vertical, int n_bottom = 0,
                                      const MeshGrading& grading = {});

/// n + 1 points from a to b whose successive spacings form a geometric progression with
/// (last spacing) / (first spacing) = ratio (ratio = 1: uniform). Endpoints are exact.
std::vector<double> geometric_points(double a, double b, int n, double ratio);

/// n + 1 points from a to b, symmetric, spacings growing geometrically from both ends towards the
/// middle with (middle spacing) / (end spacing) ~= ratio. Endpoints are exact.
std::vector<double> symmetric_graded_points(double a, double b, int n, double ratio);

}  // namespace hywave::bem
