// cover_guess.h: the exact engine's guide in double precision (it decides nothing): which few
// occluder candidates seem to cover a receiver seen from a viewpoint. The exact engine projects
// those alone and, if their exact shadows leave nothing of the receiver visible, the receiver is
// hidden (the visible part only shrinks as shadows are added) without projecting the others. No
// CGAL and no rational here: a translation unit of its own.
#pragma once
#include <cstddef>
#include <optional>
#include <vector>

#include "vkd/geometry.h"
#include "vkd/polygon_integral.h"

namespace vkd {

/// A receiver (a scene triangle clipped to B(x)) rounded to double: its scene index, its plane
/// (N . (p - A) = 0, N of any length), the projection axes i, j of its frame, its ring in 3-D and
/// projected (counter-clockwise in the projection), scene units.
struct GuideReceiver {
  std::size_t triangle = 0;
  Vec3 N{0, 0, 0}, A{0, 0, 0};
  int i = 0, j = 1;
  std::vector<Vec3> ring3;
  std::vector<Pt2<double>> ring;
};

/// Passes with fewer candidates are not guided (the guide would cost more than it saves).
constexpr std::size_t kGuideMinCandidates = 8;
/// The greedy cover gives up when what is left of the receiver is in more convex pieces.
constexpr std::size_t kGuideMaxPieces = 24;

/// The shadows of `cands` (scene indices into `tris`; the receiver's own triangle is skipped) on
/// receiver r from v, each clipped to v's side of the receiver's plane and to the pyramid over its
/// ring, then projected from v; if one seems to hold the whole ring, that one; else, if they seem
/// to cover it together (what they leave is below 1e-9 of its area), the candidates that do it,
/// taken largest shadow first and kept when they cut what is left, ascending. nullopt when they
/// seem not to, when what is left splits into more than kGuideMaxPieces pieces (a receiver partly
/// visible: the guide gives up early), or when v lies on the receiver's plane.
/// \warning double precision: a guess, to be checked exactly.
std::optional<std::vector<std::size_t>> cover_guess(const GuideReceiver& r, const Vec3& v, const std::vector<Triangle>& tris,
                                                    const std::vector<std::size_t>& cands);

/// Whether some point of receiver r is visible from v past every triangle of `cands` (scene
/// indices into `tris`; the receiver's own triangle is skipped), by segments from v to a few
/// points of the ring (its vertices' centroid, then the points halfway from there to each vertex):
/// true when one segment misses every candidate with a margin of 1e-7 (in barycentric
/// coordinates and in its own parameter) far above the rounding of the test. The receiver is then
/// not hidden from v, and a guide could only fail. False says nothing.
/// \warning double precision, with that margin: a hint, never a decision on a result.
bool sees_some_point(const GuideReceiver& r, const Vec3& v, const std::vector<Triangle>& tris,
                     const std::vector<std::size_t>& cands);

}  // namespace vkd
