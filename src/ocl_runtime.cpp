// This file is part of the stereoview module.
// The shared OpenCL runtime of the stages; see ocl_runtime.hpp. Kernels: src/opencl/*.cl,
// embedded at build time (cmake/cl2cpp.cmake) as cv::ocl::stereoview::<file>_oclsrc.
#include "ocl_runtime.hpp"

#include <atomic>
#include <map>
#include <mutex>

namespace cv {
namespace stereoview {
namespace detail {

namespace {

std::atomic<int64> g_launches(0);

/* A program's source: common.cl, then for a last aggregation pass fused with the WTA
   (-D FUSE_WTA) disparity_selection.cl, then the stage's file; cl2cpp embeds each file on its
   own and OpenCL C cannot #include embedded text. Made once per combination. */
const ocl::ProgramSource& programSource(const ocl::internal::ProgramEntry& stage, bool withSelection)
{
    static std::mutex mtx;
    typedef std::pair<const ocl::internal::ProgramEntry*, bool> Key;
    static std::map<Key, ocl::ProgramSource> composed;
    std::lock_guard<std::mutex> lock(mtx);
    const Key key(&stage, withSelection);
    std::map<Key, ocl::ProgramSource>::iterator it = composed.find(key);
    if (it == composed.end())
    {
        // The entries' text (programCode): OpenCV's ProgramSource::source() refuses a source
        // of static lifetime, which is what a ProgramEntry converts to.
        String code = String(ocl::stereoview::common_oclsrc.programCode) + "\n";
        String hash = ocl::stereoview::common_oclsrc.programHash;
        if (withSelection)
        {
            code += String(ocl::stereoview::disparity_selection_oclsrc.programCode) + "\n";
            hash += ocl::stereoview::disparity_selection_oclsrc.programHash;
        }
        code += stage.programCode;
        hash += stage.programHash;
        const String name = String(stage.name) + (withSelection ? "+wta" : "");
        it = composed.insert(std::make_pair(key, ocl::ProgramSource(stage.module, name, code, hash))).first;
    }
    return it->second;
}

/* Programs are built once per (source, options, context) and kept: cv::ocl::Context caches
   them too, but keying by our own string avoids even its source hashing, and a failed build
   is remembered (no retry per call). Kernels are created per call from the cached program
   (clCreateKernel is cheap; a cv::ocl::Kernel object cannot be re-run while in flight). */
ocl::Program getProgram(const ocl::internal::ProgramEntry& stage, const String& opts, bool withSelection)
{
    static std::mutex mtx;
    static std::map<std::string, ocl::Program> cache;
    const ocl::Context& ctx = ocl::Context::getDefault();
    const std::string key = format("%p|%d|%p|", (const void*)&stage, (int)withSelection, ctx.ptr()) + opts;
    std::lock_guard<std::mutex> lock(mtx);
    std::map<std::string, ocl::Program>::iterator it = cache.find(key);
    if (it != cache.end())
        return it->second;
    String err;
    ocl::Program prog(programSource(stage, withSelection), opts, err);
    // A failed build leaves prog empty: remembered, and the CPU path takes over.
    cache[key] = prog;
    return prog;
}

/* Work-group size: 64 x 8 (2-D) or 64 (1-D), halved (rows first) until the kernel allows
   it. OpenCV rounds the global size up to a multiple (the kernels check their range).
   Left to the driver (a null local size), PoCL ran the AW passes, AW's weights and the
   cost kernel 2-3x slower at 450x375. */
void localSize(const ocl::Kernel& k, int dims, size_t l[2])
{
    size_t maxWG = k.workGroupSize();
    if (maxWG == 0)
        maxWG = ocl::Device::getDefault().maxWorkGroupSize();
    l[0] = 64;
    l[1] = dims == 2 ? 8 : 1;
    while (l[0] * l[1] > maxWG && l[0] * l[1] > 1)
    {
        if (l[1] > 1)
            l[1] /= 2;
        else
            l[0] /= 2;
    }
}

} // namespace

int64 oclKernelLaunches()
{
    return g_launches.load();
}

Launch::Launch(const char* name, const ocl::internal::ProgramEntry& src, const String& opts, const WtaTarget* wta)
{
    const String o = !wta ? opts : opts + (wta->below ? " -D FUSE_WTA -D SUBPIXEL" : " -D FUSE_WTA");
    ocl::Program p = getProgram(src, o, wta != nullptr);
    if (p.ptr())
        k.create(name, p);
}

Launch& Launch::wta(const WtaTarget* w)
{
    if (w)
        args(KA::ReadWriteNoSize(*w->best), KA::ReadWriteNoSize(*w->disp), w->d0, w->nvalid, w->first ? 1 : 0);
    if (w && w->below)
        args(KA::PtrReadWrite(*w->below), KA::PtrReadWrite(*w->above), KA::PtrReadWrite(*w->prev));
    return *this;
}

bool Launch::run(int cols, int rows)
{
    if (!ok() || n < 0)
        return false;
    size_t g[2] = { (size_t)cols, (size_t)std::max(rows, 1) };
    size_t l[2];
    localSize(k, rows > 0 ? 2 : 1, l);
    const bool r = k.run(rows > 0 ? 2 : 1, g, l, false);
    if (r)
        g_launches++;
    return r;
}

String typeOpt(int npack)
{
    return npack == 1 ? String("-D T=float -D NPACK=1") : format("-D T=float%d -D NPACK=%d", npack, npack);
}

bool devicePlanePass(const char* name, const ocl::internal::ProgramEntry& src, const String& opts, const UMat& in, UMat& out,
                     const WtaTarget* wta)
{
    if (wta)
    {
        // Fused: the plane is not written; `out` only carries the size arguments.
        Launch l(name, src, opts, wta);
        return l.args(KA::ReadOnlyNoSize(in), KA::WriteOnly(*wta->best)).wta(wta).run(in.cols, in.rows);
    }
    out.create(in.size(), in.type());
    Launch l(name, src, opts);
    return l.args(KA::ReadOnlyNoSize(in), KA::WriteOnly(out)).run(in.cols, in.rows);
}

bool deviceHasFp64()
{
    return ocl::Device::getDefault().doubleFPConfig() > 0;
}

} // namespace detail
}} // namespace cv::stereoview
