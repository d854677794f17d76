/* pattern.h — the reference pattern of multiple scattering (SPEC §6 step 2; thesis 4.3.2,
 * 5.1.3; Nishita, Dobashi & Nakamae 1996).
 *
 * For a neighbourhood of N×N×N voxels (N odd, default 11) around a voxel c, W(Δ) is the
 * in-scattered radiance at the centre of c, towards the eye, per unit of the source
 *     S(y) = ω·σ(y)·E·I_sun(y)          (sunlight scattered per unit length at y = c + Δ)
 * so that the multiple-scattering source at c is  J_ms(c) = Σ_Δ W(Δ)·S(c+Δ),
 * a 3-D convolution. W = W₂ + W₃:
 *   W₂(Δ) = ∫ dω p(L·ω) p(ω·e) ∫_{c − rω ∈ voxel Δ} T(r) dr
 *       — light scattered once at y towards c (direction ω), then at c towards the eye e;
 *   W₃(Δ) — the same with one more scattering at an intermediate voxel z of the
 *       neighbourhood, whose scattering coefficient is ω·σ_p.
 * T(r) = exp(−σ_p·r): the pattern assumes a homogeneous medium of density ρ_p along its
 * paths (the renderer passes the mean density of the cloud's occupied voxels), because it
 * is computed once per image, for every voxel alike — the thesis' own simplification.
 *
 * Quadrature: W₂ and the first leg of W₃ by marching many directions from the centre of c
 * through the pattern's voxels exactly (the 1/r² of the solid angle cancels the r² of the
 * volume element, so even the voxel c itself is integrated exactly). The second leg of W₃
 * goes voxel to voxel with a kernel G(Δ) = ∫_{voxel Δ} T(r)/r² dV from a voxel centre
 * (angular march for the 27 nearest voxels, 4³ sub-points beyond) and the phase at the
 * voxels' centre directions; where a leg stays inside one voxel its direction is
 * unknown and the phase product is averaged over the sphere.
 */
#ifndef CLOUD_PATTERN_H
#define CLOUD_PATTERN_H

#include <cglm/struct.h>

#include "diag.h"
#include "phase.h"

typedef struct ReferencePattern {
    int size;          /* N, odd */
    int half;          /* (N − 1)/2 */
    double sigma_p;    /* extinction per world unit the pattern assumes */
    double albedo;
    float *w2;         /* owned; N³ values, index (dx+h) + N·((dy+h) + N·(dz+h)) */
    float *w3;         /* owned; N³ values, zero when the order is below 3 */
} ReferencePattern;

/* light_dir: direction sunlight travels; eye_dir: direction from the voxel towards the
 * eye (−view direction); both normalised. order: 2 or 3 (below 2 nothing is needed). */
CloudStatus pattern_compute(ReferencePattern *pattern, const PhaseTable *phase, vec3s light_dir,
                            vec3s eye_dir, double sigma_p, double albedo, int size, int order,
                            Diagnostic *d);

/* What the pattern needs that no eye changes — W₃'s second leg (the kernel G times the
 * phase towards the sun, the directions between voxels), the averaged phase products, the
 * self voxel's directions — worked out once for a light, so a view set's pictures share it.
 * pattern_compute is pattern_basis_init, pattern_compute_for_eye and pattern_basis_free. */
typedef struct PatternBasis {
    const PhaseTable *phase;   /* not owned */
    vec3s light;
    double sigma_p;
    int size, half, order;
    /* order ≥ 3 only, owned: */
    float *average;            /* ⟨p p⟩ over μ = L·ω₁ */
    double g_self;             /* G(0) */
    double *light_kernel;      /* per offset v ∈ [−(N−1), N−1]³: G(v)·p(L·v/|v|) */
    vec3s *unit;               /* per offset: v/|v| */
    vec3s *out;                /* per pattern cell z: −z/|z| (0 at the centre) */
    float *out_average;        /* per pattern cell: ⟨p p⟩ at μ = L·out(z) */
    vec3s *self_dir;           /* the self voxel's leg-1 directions */
    float *self_transmitted;   /* their solid angle times ∫T dr to the voxel's face */
    float *self_light_average; /* ⟨p p⟩ at μ = L·direction */
} PatternBasis;

CloudStatus pattern_basis_init(PatternBasis *basis, const PhaseTable *phase, vec3s light_dir,
                               double sigma_p, int size, int order, Diagnostic *d);
void pattern_basis_free(PatternBasis *basis);
size_t pattern_basis_bytes(const PatternBasis *basis);
CloudStatus pattern_compute_for_eye(ReferencePattern *pattern, const PatternBasis *basis,
                                    vec3s eye_dir, double albedo, Diagnostic *d);
/* The pattern of the eye's mean over every direction: J_ms convolved with it is the
 * direction mean (1/4π)∫L dω of the light of orders ≥ 2 rather than the phase-weighted
 * radiance towards one eye (what a view set's inside field needs, viewset.h). */
CloudStatus pattern_compute_mean(ReferencePattern *pattern, const PatternBasis *basis, double albedo,
                                 Diagnostic *d);
void pattern_free(ReferencePattern *pattern);

static inline size_t pattern_index(const ReferencePattern *p, int dx, int dy, int dz)
{
    return (size_t)(dx + p->half) +
           (size_t)p->size * ((size_t)(dy + p->half) + (size_t)p->size * (size_t)(dz + p->half));
}

static inline size_t pattern_cell_count(const ReferencePattern *p)
{
    return (size_t)p->size * (size_t)p->size * (size_t)p->size;
}

/* The i-th of n directions spread evenly over the sphere (n a multiple of 8). */
vec3s pattern_sphere_direction(int i, int n);

#endif
