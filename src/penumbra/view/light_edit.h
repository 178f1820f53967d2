#pragma once
// Edits of the scene's area lights in the viewer (docs/viewer.md, "Lights"): each light
// moved, turned about its centroid, scaled and given a new colour and intensity. An edit is
// relative to the light as loaded, so that edits never accumulate rounding, and applying
// the identity edit gives the loaded scene back exactly.
//
// The light is both an AreaLight (what the lighting pass samples and integrates, and the
// emission camera rays see) and the mesh triangles it was made from (what blocks shadow
// rays and what camera rays hit), so an edit moves both; the caller rebuilds the Embree
// scene from the result.

#include <vector>

#include "penumbra/scene/scene.h"

namespace penumbra {

struct LightEdit {
  Vec3f translation{0};    // world units
  float yawDegrees = 0;    // about world +y through the centroid
  float pitchDegrees = 0;  // about world +x through the centroid, before the yaw
  float scale = 1;         // about the centroid (> 0)
  Vec3f colour{1};         // radiance = colour x intensity (colour in [0, 1])
  float intensity = 1;

  bool operator==(const LightEdit& other) const;  // field by field, exactly
};

// The edit that leaves 'light' as it is: its radiance split into a colour whose largest
// channel is 1 and that channel's value.
LightEdit IdentityEdit(const AreaLight& light);
// IdentityEdit of every light of the scene.
std::vector<LightEdit> IdentityEdits(const Scene& scene);
// Whether 'edit' changes 'light' (IdentityEdit compared field by field).
bool IsIdentity(const LightEdit& edit, const AreaLight& light);

// Where a point of the light at 'p' goes under 'edit' (centroid c):
//   c + translation + R_y(yaw) R_x(pitch) (scale (p - c)).
Vec3f EditedPoint(const LightEdit& edit, Vec3f centroid, Vec3f p);

// 'loaded' with edits[l] applied to light l (edits.size() == loaded.lights.size()). The mesh
// vertices of a light's triangles move with it (a vertex shared with another triangle is
// copied first, so nothing else moves). Throws std::invalid_argument when an edit makes a
// light invalid (scale <= 0, a radiance that is negative or not finite).
Scene ApplyLightEdits(const Scene& loaded, const std::vector<LightEdit>& edits);

// The light of 'loaded' under 'edits' that the ray from 'origin' along the unit 'direction'
// hits first (from either side), or -1: what a click picks. Other geometry is not tested (a
// light behind a wall is picked too).
int PickLight(const Scene& loaded, const std::vector<LightEdit>& edits, Vec3f origin, Vec3f direction);

}  // namespace penumbra
