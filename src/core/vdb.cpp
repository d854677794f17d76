// vdb.cpp — density grids in OpenVDB files (see vdb.h). The only C++ of the project:
// OpenVDB is a C++ library, so it stays behind vdb.h's C interface, in this one file.
#include "vdb.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>

#include <csignal>

#include <fcntl.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <openvdb/openvdb.h>
#include <openvdb/io/Stream.h>
#include <openvdb/tools/Dense.h>
#include <openvdb/util/logging.h>
#include <tbb/global_control.h>

extern "C" {
#include "atomic_file.h"
#include "input_file.h"
}

namespace {

std::once_flag initialized;

// The child reader's caps (vdb_load_density).
#if defined(__SANITIZE_ADDRESS__)
#define CLOUD_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CLOUD_UNDER_ASAN 1
#endif
#endif
#ifndef CLOUD_UNDER_ASAN
#define CLOUD_UNDER_ASAN 0
#endif
[[maybe_unused]] const double VDB_READ_BYTES_BASE = 1024.0 * 1048576.0;
[[maybe_unused]] const double VDB_READ_BYTES_PER_FILE_BYTE = 64.0;
const rlim_t VDB_READ_SECONDS = 15;
const double VDB_READ_WALL_SECONDS = 25.0;       // and per MiB of the file:
const double VDB_READ_WALL_SECONDS_PER_MB = 0.5;

// The dense grid's whole index box, which zeros (inactive in a VDB) would otherwise lose.
const char *const BOX_MIN_KEY = "cloudtools_box_min";
const char *const BOX_MAX_KEY = "cloudtools_box_max";

void initialize()
{
    std::call_once(initialized, [] {
        openvdb::initialize();
        // Library code never prints (internals.md): OpenVDB's warnings about a file
        // become our errors, not lines on stderr.
        openvdb::logging::setLevel(openvdb::logging::Level::Fatal);
    });
}

CloudStatus fail(Diagnostic *d, CloudStatus status, const char *path, const std::string &message)
{
    return diag_set(d, status, path, 0, 0, "%s", message.c_str());
}

// A linear map with one scale on every axis and no rotation or shear: what a grid of
// cubic voxels on the axes is. Returns its voxel size, or 0 when the map is not that.
double uniform_voxel_size(const openvdb::math::Transform &transform)
{
    if (!transform.isLinear())
        return 0.0;
    openvdb::math::Mat4d m = transform.baseMap()->getAffineMap()->getMat4();
    double s = m(0, 0);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double want = i == j ? s : 0.0;
            if (!(std::fabs(m(i, j) - want) <= 1e-9 * std::fabs(s)))
                return 0.0;
        }
    return s > 0.0 && std::isfinite(s) ? s : 0.0;
}

} // namespace

extern "C" int vdb_has_magic(const unsigned char *bytes, size_t length)
{
    return length >= 4 && bytes[0] == 0x20 && bytes[1] == 0x42 && bytes[2] == 0x44 && bytes[3] == 0x56;
}

// Reads the grid in this process (the child of vdb_load_density).
static CloudStatus load_here(const char *path, VoxelGrid *out, VdbPlacement *placement, Diagnostic *d)
{
    initialize();
    CloudStatus status = CLOUD_OK;
    try {
        openvdb::io::File file(path);
        file.open(false); // no delayed loading: the file is read now, not kept mapped
        openvdb::FloatGrid::Ptr grid;
        std::string first_float;
        for (auto name = file.beginName(); name != file.endName(); ++name) {
            openvdb::GridBase::Ptr base = file.readGridMetadata(name.gridName());
            if (!base->isType<openvdb::FloatGrid>())
                continue;
            if (name.gridName() == "density") {
                first_float = name.gridName();
                break;
            }
            if (first_float.empty())
                first_float = name.gridName();
        }
        if (first_float.empty()) {
            file.close();
            return fail(d, CLOUD_ERR_VALUE, path, "holds no float grid (a fog volume named 'density' is what is read)");
        }
        grid = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid(first_float));
        file.close();
        std::snprintf(placement->grid_name, sizeof placement->grid_name, "%s", first_float.c_str());
        double voxel = uniform_voxel_size(grid->transform());
        if (voxel == 0.0)
            return fail(d, CLOUD_ERR_VALUE, path,
                        "grid '" + first_float +
                            "' has a rotated, sheared, non-uniform or non-linear transform: only cubic "
                            "voxels on the axes can be read (resample it, e.g. in Houdini or vdb_tool)");
        openvdb::CoordBBox box = grid->evalActiveVoxelBoundingBox();
        // A grid we wrote says its whole box (zeros are inactive in a VDB): it reads back
        // as the same dense grid, so the same picture.
        openvdb::Vec3IMetadata::Ptr lo = grid->getMetadata<openvdb::Vec3IMetadata>(BOX_MIN_KEY),
                                    hi = grid->getMetadata<openvdb::Vec3IMetadata>(BOX_MAX_KEY);
        if (lo && hi) {
            openvdb::CoordBBox declared(openvdb::Coord(lo->value()), openvdb::Coord(hi->value()));
            if (!declared.empty() && (box.empty() || declared.isInside(box)))
                box = declared;
        }
        if (box.empty())
            return fail(d, CLOUD_ERR_VALUE, path, "grid '" + first_float + "' has no active voxel");
        openvdb::Coord dim = box.dim();
        if (dim.x() > GRID_MAX_DIMENSION || dim.y() > GRID_MAX_DIMENSION || dim.z() > GRID_MAX_DIMENSION ||
            (double)dim.x() * dim.y() * dim.z() > (double)GRID_MAX_VOXELS) {
            char message[256];
            std::snprintf(message, sizeof message,
                          "grid '%s' spans %d x %d x %d voxels, beyond the limit of %d per axis and %zu in all",
                          first_float.c_str(), dim.x(), dim.y(), dim.z(), GRID_MAX_DIMENSION,
                          (size_t)GRID_MAX_VOXELS);
            return fail(d, CLOUD_ERR_LIMIT, path, message);
        }
        status = grid_init(out, dim.x(), dim.y(), dim.z(), d);
        if (status != CLOUD_OK)
            return status;
        // LayoutXYZ: x fastest, as a density file stores its values.
        openvdb::tools::Dense<float, openvdb::tools::LayoutXYZ> dense(box, out->density);
        openvdb::tools::copyToDense(*grid, dense);
        size_t n = grid_voxel_count(out);
        for (size_t i = 0; i < n; i++) {
            float v = out->density[i];
            if (!(v >= 0.0f && v <= 1.0f)) {
                size_t x = i % (size_t)out->nx, y = i / (size_t)out->nx % (size_t)out->ny,
                       z = i / ((size_t)out->nx * (size_t)out->ny);
                char message[256];
                std::snprintf(message, sizeof message,
                              "grid '%s': density %g at voxel (%d, %d, %d) is not within [0, 1] (SPEC 4); "
                              "scale the volume so its densest voxel is 1",
                              first_float.c_str(), (double)v, box.min().x() + (int)x, box.min().y() + (int)y,
                              box.min().z() + (int)z);
                grid_free(out);
                return fail(d, CLOUD_ERR_VALUE, path, message);
            }
            out->density[i] = v + 0.0f; // -0 reads as 0
        }
        placement->voxel_size = voxel;
        openvdb::Vec3d origin = grid->indexToWorld(box.min());
        for (int a = 0; a < 3; a++)
            placement->origin[a] = origin[a];
        return CLOUD_OK;
    } catch (const std::exception &e) {
        grid_free(out);
        return fail(d, CLOUD_ERR_VALUE, path, std::string("not a readable OpenVDB file: ") + e.what());
    } catch (...) {
        grid_free(out);
        return fail(d, CLOUD_ERR_VALUE, path, "not a readable OpenVDB file");
    }
}

namespace {

// What the child sends before the voxels.
struct LoadReply {
    CloudStatus status;
    int nx, ny, nz;
    VdbPlacement placement;
    Diagnostic diag;
};

bool write_all(int fd, const void *data, size_t size)
{
    const char *p = static_cast<const char *>(data);
    while (size > 0) {
        ssize_t n = write(fd, p, size);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            return false;
        p += n;
        size -= (size_t)n;
    }
    return true;
}

double now_seconds()
{
    timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

// Reads size bytes unless the deadline (now_seconds) passes first.
bool read_all(int fd, void *data, size_t size, double deadline)
{
    char *p = static_cast<char *>(data);
    while (size > 0) {
        double left = deadline - now_seconds();
        if (left <= 0.0)
            return false;
        pollfd ready = {fd, POLLIN, 0};
        int polled = poll(&ready, 1, (int)(left * 1000.0) + 1);
        if (polled < 0 && errno == EINTR)
            continue;
        if (polled <= 0)
            return false;
        ssize_t n = read(fd, p, size);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            return false;
        p += n;
        size -= (size_t)n;
    }
    return true;
}

} // namespace

// OpenVDB's reader trusts the lengths in its files: a few hostile bytes can make it
// allocate gigabytes, spin, or crash. So the file is read in a child process under an
// address-space and CPU cap (VDB_READ_BYTES_BASE + VDB_READ_BYTES_PER_FILE_BYTE × the
// file's size; VDB_READ_SECONDS), which sends the dense grid back through a pipe; any
// failure of the child is a clean error here. (Called before the renderer starts its
// threads, so the fork copies one thread.)
extern "C" CloudStatus vdb_load_density(const char *path, VoxelGrid *out, VdbPlacement *placement, Diagnostic *d)
{
    out->nx = out->ny = out->nz = 0;
    out->density = nullptr;
    std::memset(placement, 0, sizeof *placement);
    // input_file.h's rule (no devices, no waiting on a FIFO) before OpenVDB opens it.
    InputFile in;
    CloudStatus status = input_file_open(&in, path, "density file", d);
    if (status != CLOUD_OK)
        return status;
    long long file_size = in.size;
    input_file_close(&in);
    if (file_size < 0)
        return diag_set(d, CLOUD_ERR_IO, path, 0, 0, "cannot read: an OpenVDB file must be a regular file");
#if defined(CLOUD_VDB_IN_PROCESS)
    // The sanitizer build (cmake -DCLOUD_SANITIZE=ON) reads in this process: GCC 12's
    // AddressSanitizer runtime was seen to deadlock in a forked child (a lock of its
    // allocator held across fork), and that build is for finding our own bugs. Hostile
    // files are contained in every other build.
    status = load_here(path, out, placement, d);
    if (status != CLOUD_OK)
        grid_free(out);
    return status;
#endif
    int fds[2];
    if (pipe(fds) != 0)
        return diag_set(d, CLOUD_ERR_IO, path, 0, 0, "cannot read: %s", std::strerror(errno));
    std::fflush(nullptr);
    pid_t child = fork();
    if (child < 0) {
        int err = errno;
        close(fds[0]);
        close(fds[1]);
        return diag_set(d, CLOUD_ERR_IO, path, 0, 0, "cannot read: %s", std::strerror(err));
    }
    if (child == 0) {
        close(fds[0]);
        signal(SIGPIPE, SIG_IGN);
        // OpenVDB logs warnings about odd files; library code never prints
        // (internals.md): what matters comes back as the reply's diagnostic.
        int quiet = open("/dev/null", O_WRONLY);
        if (quiet >= 0) {
            dup2(quiet, STDOUT_FILENO); // (its logger writes to standard output)
            dup2(quiet, STDERR_FILENO);
        }
#if !CLOUD_UNDER_ASAN
        // (AddressSanitizer reserves terabytes of address space: no cap under it.)
        rlimit memory;
        memory.rlim_cur = memory.rlim_max =
            (rlim_t)(VDB_READ_BYTES_BASE + VDB_READ_BYTES_PER_FILE_BYTE * (double)file_size);
        setrlimit(RLIMIT_AS, &memory);
#endif
        rlimit cpu;
        cpu.rlim_cur = cpu.rlim_max = VDB_READ_SECONDS;
        setrlimit(RLIMIT_CPU, &cpu);
        LoadReply reply;
        std::memset(&reply, 0, sizeof reply);
        VoxelGrid grid;
        // One thread: TBB's workers spin while they wait, which on a busy machine (and
        // under the sanitizers) made a small file's read take tens of seconds; the copy
        // into the dense grid is memory-bound anyway.
        tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
        reply.status = load_here(path, &grid, &reply.placement, &reply.diag);
        reply.nx = grid.nx;
        reply.ny = grid.ny;
        reply.nz = grid.nz;
        bool sent = write_all(fds[1], &reply, sizeof reply) &&
                    (reply.status != CLOUD_OK || write_all(fds[1], grid.density, sizeof(float) * grid_voxel_count(&grid)));
        _exit(sent ? 0 : 1);
    }
    close(fds[1]);
    // A wall-clock bound as well as the child's CPU cap: it holds where the address-space
    // cap cannot be set (under AddressSanitizer) and whatever the child waits on.
    double deadline = now_seconds() + VDB_READ_WALL_SECONDS + VDB_READ_WALL_SECONDS_PER_MB * (double)file_size / 1048576.0;
    LoadReply reply;
    bool got = read_all(fds[0], &reply, sizeof reply, deadline);
    if (got && reply.status == CLOUD_OK) {
        status = grid_init(out, reply.nx, reply.ny, reply.nz, d);
        if (status == CLOUD_OK &&
            !read_all(fds[0], out->density, sizeof(float) * grid_voxel_count(out), deadline)) {
            grid_free(out);
            got = false;
        }
    }
    close(fds[0]);
    bool late = !got && now_seconds() >= deadline;
    if (late)
        kill(child, SIGKILL);
    int wstatus = 0;
    while (waitpid(child, &wstatus, 0) < 0 && errno == EINTR) {
    }
    if (!got) {
        grid_free(out);
        if (late || (WIFSIGNALED(wstatus) && WTERMSIG(wstatus) == SIGXCPU))
            return diag_set(d, CLOUD_ERR_VALUE, path, 0, 0, "not a readable OpenVDB file (its reader ran out of time)");
        if (WIFSIGNALED(wstatus))
            return diag_set(d, CLOUD_ERR_VALUE, path, 0, 0, "not a readable OpenVDB file (its reader crashed on it)");
        return diag_set(d, CLOUD_ERR_VALUE, path, 0, 0, "not a readable OpenVDB file");
    }
    if (reply.status != CLOUD_OK) {
        if (d)
            *d = reply.diag;
        return reply.status;
    }
    if (status != CLOUD_OK)
        return status;
    *placement = reply.placement;
    return CLOUD_OK;
}

extern "C" CloudStatus vdb_save_density(const VoxelGrid *grid, const char *path, const VdbPlacement *placement,
                                        Diagnostic *d)
{
    initialize();
    openvdb::GridPtrVec grids;
    try {
        openvdb::FloatGrid::Ptr vdb = openvdb::FloatGrid::create(0.0f);
        vdb->setName(placement->grid_name[0] ? placement->grid_name : "density");
        vdb->setGridClass(openvdb::GRID_FOG_VOLUME);
        double voxel = placement->voxel_size > 0.0 ? placement->voxel_size : 1.0;
        openvdb::math::Transform::Ptr transform = openvdb::math::Transform::createLinearTransform(voxel);
        transform->postTranslate(openvdb::Vec3d(placement->origin[0], placement->origin[1], placement->origin[2]));
        vdb->setTransform(transform);
        openvdb::CoordBBox box(openvdb::Coord(0, 0, 0), openvdb::Coord(grid->nx - 1, grid->ny - 1, grid->nz - 1));
        openvdb::tools::Dense<const float, openvdb::tools::LayoutXYZ> dense(box, grid->density);
        openvdb::tools::copyFromDense(dense, *vdb, 0.0f); // zeros stay inactive background
        vdb->insertMeta("written_by", openvdb::StringMetadata("cloudgen (cloudtools)"));
        vdb->insertMeta(BOX_MIN_KEY, openvdb::Vec3IMetadata(openvdb::Vec3i(0, 0, 0)));
        vdb->insertMeta(BOX_MAX_KEY, openvdb::Vec3IMetadata(openvdb::Vec3i(grid->nx - 1, grid->ny - 1, grid->nz - 1)));
        grids.push_back(vdb);
    } catch (const std::exception &e) {
        return fail(d, CLOUD_ERR_IO, path, std::string("cannot write OpenVDB: ") + e.what());
    }
    AtomicFile file;
    CloudStatus status = atomic_file_open(&file, path, d);
    if (status != CLOUD_OK)
        return status;
    try {
        if (file.temp_path) {
            // The file format (with its grid offsets) into the temporary, renamed below.
            openvdb::io::File(file.temp_path).write(grids);
        } else {
            // A FIFO, a device or standard output cannot seek: the stream format.
            std::ostringstream stream(std::ios_base::binary);
            openvdb::io::Stream(stream).write(grids);
            std::string bytes = stream.str();
            if (std::fwrite(bytes.data(), 1, bytes.size(), file.stream) != bytes.size())
                throw std::runtime_error(std::strerror(errno));
        }
    } catch (const std::exception &e) {
        atomic_file_abort(&file);
        return fail(d, CLOUD_ERR_IO, path, std::string("cannot write OpenVDB: ") + e.what());
    }
    return atomic_file_commit(&file, d);
}
