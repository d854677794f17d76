// make_vdb — writes the OpenVDB files the tests need that neither cloudgen nor vdb_tool
// makes: a rotated grid, a non-uniform one, one without a float grid, one whose density
// exceeds 1, and one with two float grids of which the second is named "density".
//   make_vdb KIND OUT.vdb     KIND: rotated, nonuniform, nofloat, dense, named, negative
#include <cstdio>
#include <cstring>
#include <string>

#include <openvdb/openvdb.h>

static openvdb::FloatGrid::Ptr ball(const char *name, float peak)
{
    openvdb::FloatGrid::Ptr g = openvdb::FloatGrid::create(0.0f);
    g->setName(name);
    auto a = g->getAccessor();
    for (int k = 0; k < 8; k++)
        for (int j = 0; j < 8; j++)
            for (int i = 0; i < 8; i++) {
                double r = std::sqrt((i - 3.5) * (i - 3.5) + (j - 3.5) * (j - 3.5) + (k - 3.5) * (k - 3.5));
                if (r < 4.0)
                    a.setValue(openvdb::Coord(i, j, k), peak * (float)(1.0 - r / 4.0));
            }
    return g;
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        std::fputs("usage: make_vdb rotated|nonuniform|nofloat|dense|named|negative|escape OUT.vdb\n", stderr);
        return 2;
    }
    openvdb::initialize();
    std::string kind = argv[1];
    openvdb::GridPtrVec grids;
    if (kind == "rotated") {
        openvdb::FloatGrid::Ptr g = ball("density", 1.0f);
        openvdb::math::Transform::Ptr t = openvdb::math::Transform::createLinearTransform(0.5);
        t->postRotate(0.3, openvdb::math::Y_AXIS);
        g->setTransform(t);
        grids.push_back(g);
    } else if (kind == "nonuniform") {
        openvdb::FloatGrid::Ptr g = ball("density", 1.0f);
        openvdb::math::Transform::Ptr t = openvdb::math::Transform::createLinearTransform(1.0);
        t->postScale(openvdb::Vec3d(1.0, 2.0, 1.0));
        g->setTransform(t);
        grids.push_back(g);
    } else if (kind == "nofloat") {
        openvdb::Vec3SGrid::Ptr v = openvdb::Vec3SGrid::create();
        v->setName("velocity");
        v->getAccessor().setValue(openvdb::Coord(1, 1, 1), openvdb::Vec3s(1, 0, 0));
        grids.push_back(v);
    } else if (kind == "dense") {
        grids.push_back(ball("density", 2.5f));
    } else if (kind == "negative") {
        grids.push_back(ball("density", -0.5f));
    } else if (kind == "escape") {
        // a grid whose name holds a terminal escape sequence, dense enough to be refused
        // with its name quoted
        grids.push_back(ball("\033[31mred", 2.5f));
    } else if (kind == "named") {
        grids.push_back(ball("temperature", 0.25f)); // first, but not the one read
        grids.push_back(ball("density", 1.0f));
    } else {
        std::fprintf(stderr, "make_vdb: unknown kind '%s'\n", argv[1]);
        return 2;
    }
    openvdb::io::File(argv[2]).write(grids);
    return 0;
}
