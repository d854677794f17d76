/* cumulus.h — the cumulus shape model (`shape cumulus` in a cloud description).
 *
 * The same ellipsoids, with billowing surfaces: the way production skies get their
 * cauliflower lobes (Schneider & Vos, "The real-time volumetric cloudscapes of Horizon
 * Zero Dawn", SIGGRAPH 2015 Advances in Real-Time Rendering, and GPU Pro 7 (2016): a
 * Worley detail field that dilates and erodes the base shape, billowy above and wispy in
 * the lowest tenth of the cloud, a flat base and a height profile), written as a
 * displacement of each ellipsoid's surface in the manner of Wrenninge's pyroclastic
 * volumes (Production Volume Rendering, 2012, ch. 7: the level set moved by fractal noise
 * along its normal, so the result stays one connected body without floating specks).
 *
 * For an ellipsoid with semi-axes a and normalised radius r (r = 1 on its surface):
 *
 *   D(p)  = Σ_o g^o · B(p / L_o + off_o) / Σ_o g^o          the billow field, in [0,1]
 *           B(q) = √(1 − min(F1(q)² / 0.65², 1)), F1 the distance to the nearest of one
 *           feature point per unit cell (Worley 1996), jittered within [0.15, 0.85):
 *           hemispherical lobes of radius 0.65 cell, creases between them;
 *           L_0 = `lobe size` (default 0.6 · (a_x a_y a_z)^(1/3)), L_o = L_0 / 2^o, every
 *           octave with L_o ≥ 2 voxels (at most 8); g = `roughness` (0.6): the amplitude
 *           ratio of an octave to the next, 2^−H with H ≈ 0.7, the exponent of a
 *           fractal edge of dimension ≈ 2 − H ≈ 1.3 (Lovejoy 1982: 1.35 for real clouds)
 *   t     = clamp((y − base) / (wisps · (top − base)), 0, 1)  0 at the base, 1 above the
 *           wispy part
 *   D'    = (1 − t)(1 − D) + t·D                     billowy above, inverted (wisps) below
 *   r_s   = 1 + A·(2D' − 1) − A·(1 − t)              where the surface now is, A = billows:
 *           the surface moves by ±A of the radius, and in by up to A more towards the base
 *   ρ     = (ρ_c + (ρ_b − ρ_c)·min(r / r_s, 1)) · m_s · m_b
 *           m_s = clamp((r_s − r) / (w·|∇r|) + ½, 0, 1)   the surface, w = 1.5 voxels wide
 *           m_b = clamp((y − base) / w + ½, 0, 1)           the flat base
 *
 * Three optional items change it (issue 15's second round; without them the formulas
 * above hold bit for bit):
 *
 *   relief V   A = V·L_0·r/|p − c| instead of `billows`: the surface moves by
 *              V·L_0·(2D' − 1) voxels along the ray from the centre (and in by V·L_0 more
 *              at the base: Wrenninge's pyroclastic sphere, displaced radially in
 *              distance, on an ellipsoid), so lobes are as
 *              tall on the short axis of a flat ellipsoid as on its long ones — round, not
 *              flattened on a humilis' top — and as tall as the lobe size says: V ≈ 1 makes
 *              each octave's lobes about as tall as they are wide (the cauliflower)
 *   turrets C  only a fraction C of the lattice cells (chosen by a second hash of the cell)
 *              hold a feature point, so each octave's lobes stand apart with clefts between
 *              them, where the next octave's lobes fill in — separate thermals (Scorer &
 *              Ludlam's bubbles), not a uniform carpet whose envelope seen from the side is
 *              smooth. The 2×2×2 search stays exact: a missing point only lengthens F1.
 *   taper F over T   the horizontal semi-axes are scaled by
 *              F + (1 − F)·s((y − base) / (T·(top − base))), s the smoothstep on [0,1]:
 *              the base is F as wide as the body, which bulges above it over the lowest
 *              T (default 0.4) of the height, so the flanks just above the base lie in the
 *              shade of the body (mediocris and congestus are widest well above their base)
 *
 * and 0 outside the ellipsoid of semi-axes a·(1 + A) + 2w (with relief, a + V·L_0 +
 * 2w·max a / (F·min a), which holds every point the formulas can reach). base defaults to the lowest
 * point of the ellipsoids, top is the highest point of their grown extents. The noise is
 * a pure function of (seed, octave, lattice cell): no state, no order dependence, so the
 * grid does not depend on the thread count. The lobes are multi-scale, not per-voxel
 * noise: the finest are 2 voxels across and carry g^(n−1) of the amplitude.
 */
#ifndef CLOUD_CUMULUS_H
#define CLOUD_CUMULUS_H

#include <stddef.h>
#include <stdint.h>

#include "cloud_desc.h"
#include "diag.h"

enum { CUMULUS_MAX_OCTAVES = 8 };

/* What one ellipsoid needs, worked out once. */
typedef struct CumulusEllipsoid {
    double outer[3];                   /* semi-axes of the ellipsoid outside which ρ = 0 */
    double lobe_voxels;                /* L_0 */
    int octaves;
    double inverse_cell[CUMULUS_MAX_OCTAVES]; /* 1 / L_o */
    double weight[CUMULUS_MAX_OCTAVES];       /* g^o / Σ g^o */
    double rest[CUMULUS_MAX_OCTAVES + 1];     /* Σ_{o' ≥ o} weight[o'] */
} CumulusEllipsoid;

typedef struct CumulusModel {
    const CloudDesc *desc;
    uint32_t seed;
    double billows;                    /* A */
    uint32_t key[CUMULUS_MAX_OCTAVES];  /* each octave's hash key */
    double offset[CUMULUS_MAX_OCTAVES][3]; /* each octave's lattice shift, in cells */
    double base_y, top_y, wisp_height;
    double relief;                     /* V, 0: billows as a fraction of the radius */
    uint32_t cover_threshold;          /* cells whose cover hash is below it hold a point;
                                          CUMULUS_COVER_ALL: every cell, no hash */
    double taper, taper_height;        /* F and T·(top − base); taper 1: none */
    CumulusEllipsoid *ellipsoids;      /* owned, one per ellipsoid of desc */
} CumulusModel;

/* Works out the model for desc (whose shape is CLOUD_SHAPE_CUMULUS); desc must outlive it.
 * CLOUD_ERR_NOMEM with d filled when out of memory. */
CloudStatus cumulus_model_init(CumulusModel *model, const CloudDesc *desc, Diagnostic *d);

void cumulus_model_free(CumulusModel *model);

/* ρ of ellipsoid `index` at object point p, before the noise factors: 0 outside. */
double cumulus_density(const CumulusModel *model, size_t index, double px, double py, double pz);

#define CUMULUS_COVER_ALL 0x1000000U /* 2^24 */

/* The billow basis B at a point in cell units, for octave `octave`: in [0,1]. */
double cumulus_billow(uint32_t seed, int octave, double x, double y, double z);

/* The same with only the cells whose cover hash (24 bits) is below cover_threshold holding
 * a feature point (`turrets`); CUMULUS_COVER_ALL gives cumulus_billow. */
double cumulus_billow_cover(uint32_t seed, int octave, uint32_t cover_threshold, double x,
                            double y, double z);

#endif
