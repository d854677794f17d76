/* test_noise — the noise field: the thesis' interpolations, bounds, determinism,
 * independence from the box it was made for, and that it is noise at all. */
#include "check.h"
#include "noise.h"

static NoiseSettings settings(NoiseInterpolation interp, int smoothing)
{
    CloudDesc desc;
    cloud_desc_init(&desc);
    NoiseSettings s = desc.noise;
    s.interpolation = interp;
    s.smoothing = smoothing;
    s.scale_voxels = 8.0;
    s.octaves = 4;
    return s;
}

static void test_interpolations(void)
{
    CHECK_NEAR(noise_cosine_interpolate(2.0, 5.0, 0.0), 2.0, 1e-12);
    CHECK_NEAR(noise_cosine_interpolate(2.0, 5.0, 1.0), 5.0, 1e-12);
    CHECK_NEAR(noise_cosine_interpolate(2.0, 5.0, 0.5), 3.5, 1e-12);
    /* The thesis' cubic passes through v1 at 0 and v2 at 1. */
    CHECK_NEAR(noise_cubic_interpolate(1.0, 2.0, 4.0, 3.0, 0.0), 2.0, 1e-12);
    CHECK_NEAR(noise_cubic_interpolate(1.0, 2.0, 4.0, 3.0, 1.0), 4.0, 1e-12);
    CHECK_NEAR(noise_cubic_interpolate(0.0, 1.0, 2.0, 3.0, 0.5), 1.5, 1e-12); /* exact on a line */
}

static void test_field(NoiseInterpolation interp, int smoothing)
{
    NoiseSettings s = settings(interp, smoothing);
    int lo[3] = {-20, -20, -20}, hi[3] = {20, 20, 20};
    int lo2[3] = {-5, 0, 3}, hi2[3] = {60, 40, 30};
    NoiseField *a = noise_field_create(&s, 0, lo, hi, NULL);
    NoiseField *b = noise_field_create(&s, 0, lo2, hi2, NULL);
    NoiseField *other = noise_field_create(&s, 1, lo, hi, NULL);
    CHECK(a && b && other);
    double sum = 0.0, sum2 = 0.0, lo_seen = 1.0, hi_seen = -1.0;
    int count = 0, box_mismatch = 0, streams_equal = 0;
    for (int z = -20; z <= 20; z++)
        for (int y = -20; y <= 20; y++)
            for (int x = -20; x <= 20; x++) {
                double v = noise_field_sample(a, x, y, z);
                sum += v;
                sum2 += v * v;
                count++;
                lo_seen = fmin(lo_seen, v);
                hi_seen = fmax(hi_seen, v);
                if (x >= -5 && y >= 0 && z >= 3 && noise_field_sample(b, x, y, z) != v)
                    box_mismatch++;
                if (noise_field_sample(other, x, y, z) == v)
                    streams_equal++;
            }
    double mean = sum / count, sd = sqrt(sum2 / count - mean * mean);
    CHECK(lo_seen >= -1.0 && hi_seen <= 1.0);
    CHECK(fabs(mean) < 0.1);
    CHECK(sd > (smoothing ? 0.03 : 0.08)); /* not constant */
    CHECK(box_mismatch == 0);              /* the value at a point does not depend on the box */
    CHECK(streams_equal < count / 100);    /* streams are independent fields */
    /* Deterministic: a new field of the same settings gives the same values. */
    NoiseField *again = noise_field_create(&s, 0, lo, hi, NULL);
    CHECK(noise_field_sample(again, 3.0, -7.0, 11.0) == noise_field_sample(a, 3.0, -7.0, 11.0));
    noise_field_destroy(again);
    noise_field_destroy(a);
    noise_field_destroy(b);
    noise_field_destroy(other);
}

static void test_octave_limit(void)
{
    NoiseSettings s = settings(NOISE_INTERP_COSINE, 0);
    s.scale_voxels = 4.0;
    s.octaves = 10; /* spacings 4, 2, 1, then sub-voxel ones that are dropped */
    int lo[3] = {0, 0, 0}, hi[3] = {10, 10, 10};
    NoiseField *f = noise_field_create(&s, 0, lo, hi, NULL);
    CHECK(noise_field_octaves(f) == 3);
    noise_field_destroy(f);
    noise_field_destroy(NULL);
}

int main(void)
{
    test_interpolations();
    test_field(NOISE_INTERP_COSINE, 0);
    test_field(NOISE_INTERP_COSINE, 1);
    test_field(NOISE_INTERP_CUBIC, 0);
    test_field(NOISE_INTERP_GRADIENT, 0);
    test_octave_limit();
    CHECK_DONE();
}
