// The GGX microfacet reflection of Cycles' Glossy BSDF (Smith shadowing, separable; no Fresnel:
// the closure's colour scales it), the studio model's specular lobe. `alpha` is roughness
// squared, as Cycles and glTF square it. Cosines are of the shading normal with the light (nl),
// the eye (nv) and their half vector (nh).
#pragma once

namespace edgebench::render {

// What a sun of irradiance E adds to the reflected radiance, over E: D G / (4 nl nv) x nl.
// nl and nv must be > 0.
float ggx_reflection(float nl, float nv, float nh, float alpha);

// The lobe's directional albedo: the integral of D G / (4 nl nv) x nl over the hemisphere, i.e.
// what a uniform white sky of radiance 1 reflects toward the eye. From a 32 x 32 table over
// (nv, alpha), built once by a stratified quadrature of 32 x 32 half vectors per entry
// (~1 M evaluations, a few milliseconds, on first use), interpolated bilinearly.
float ggx_directional_albedo(float nv, float alpha);

}  // namespace edgebench::render
