#include "MatStructureCheck.h"

#include "koopman/Error.h"
#include "koopman/data/SafeInput.h"

#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>

namespace koopman::detail {

namespace {

// MAT-file level 5 (MathWorks, "MAT-File Format", 2023): data types and array classes.
constexpr std::uint32_t miINT8 = 1;
constexpr std::uint32_t miINT32 = 5;
constexpr std::uint32_t miUINT32 = 6;
constexpr std::uint32_t miMATRIX = 14;
constexpr std::uint32_t miCOMPRESSED = 15;
constexpr std::uint32_t mxCELL = 1;
constexpr std::uint32_t mxSTRUCT = 2;
constexpr std::uint32_t mxSPARSE = 5;
constexpr std::uint32_t mxFUNCTION = 16;
constexpr std::uint32_t mxOPAQUE = 17;

struct Tag {
    std::uint32_t type = 0;
    std::uint64_t size = 0;   ///< bytes of data
    std::size_t data = 0;     ///< offset of the data
    std::size_t next = 0;     ///< offset of the element after this one (8-byte aligned)
};

class Walker {
public:
    Walker(std::string_view bytes, bool swap, std::string place)
        : bytes_(bytes), swap_(swap), place_(std::move(place)) {}

    /// The tag at `at`, or throws when it does not fit in [at, end).
    Tag tagAt(std::size_t at, std::size_t end) const {
        if (at + 8 > end)
            fail("a data element is cut short");
        const std::uint32_t first = u32(at);
        Tag t;
        if ((first >> 16) != 0) { // small data element: size and type in 4 bytes, data in 4
            t.type = first & 0xffffu;
            t.size = first >> 16;
            t.data = at + 4;
            t.next = at + 8;
            if (t.size > 4)
                fail("a small data element claims more than 4 bytes");
            return t;
        }
        t.type = first;
        t.size = u32(at + 4);
        t.data = at + 8;
        const std::uint64_t padded = t.type == miCOMPRESSED ? t.size : (t.size + 7) / 8 * 8;
        if (t.size > end - t.data)
            fail("a data element claims " + std::to_string(t.size) + " bytes where " +
                 std::to_string(end - t.data) + " are left");
        t.next = std::size_t(std::min<std::uint64_t>(t.data + padded, end));
        return t;
    }

    /// Checks one miMATRIX element's content [begin, end): its declared element counts must
    /// fit in the bytes it has, recursively for cells and structs.
    ///
    /// libmatio does not follow an array's tags to find its parts: it takes the flags from
    /// bytes 0–15, the dimensions' tag from byte 16, and the name's tag right after the
    /// dimensions, whatever sizes those tags claim. A walk that followed the tags could
    /// check one layout while matio reads another (a fuzz finding: a flags tag claiming 11
    /// bytes hid a struct's 1.4 GB field-name table from this walk). So an array must have
    /// the one layout every writer (MATLAB, Octave, SciPy, matio) produces, where following
    /// the tags and reading at fixed places agree; any other is refused as damaged.
    void matrix(std::size_t begin, std::size_t end, int depth) const {
        if (depth > kMaxDepth)
            fail("arrays nested deeper than " + std::to_string(kMaxDepth));
        if (begin == end) {
            if (depth == 0) // matio would take the next variable's bytes as this one's header
                fail("a variable without content");
            return; // an empty cell element (matio skips it)
        }
        if ((end - begin) % 8 != 0)
            fail("an array whose size is not a multiple of 8 bytes");
        if (begin + 16 > end)
            fail("an array without its flags");
        // matio takes miINT32 as well as miUINT32 for the flags of a top-level variable.
        const std::uint32_t flagsType = u32(begin);
        if ((flagsType != miUINT32 && flagsType != miINT32) || u32(begin + 4) != 8)
            fail("an array's flags are not 8 bytes of miUINT32");
        // Every class has an 8-byte tag after its flags (an object's name, or dimensions).
        if (begin + 24 > end)
            fail("an array without its dimensions");
        const std::uint32_t cls = u32(begin + 8) & 0xffu;
        const std::uint32_t nzmax = u32(begin + 12);
        if (cls == mxOPAQUE && u32(begin + 16) != miINT32) {
            // A MATLAB object has no dimensions: matio reads its name at byte 16 when it is
            // compressed, at byte 24 (after an 8-byte "dimensions" tag of rank 0) when not.
            // Each name it may read is sized from its tag (a fuzz input declared 4.2 GB and
            // had matio touch them): each must fit.
            if (tagAt(begin + 16, end).type != miINT8)
                fail("an object's name is not miINT8");
            if (begin + 32 <= end && u32(begin + 24) == miINT8)
                (void)tagAt(begin + 24, end);
            return; // matio reads nothing else of an object
        }
        const Tag dims = tagAt(begin + 16, end);
        if (u32(begin + 16) != miINT32 || dims.size % 4 != 0)
            fail("an array's dimensions are not miINT32");
        std::uint64_t count = 1;
        for (std::uint64_t i = 0; i + 4 <= dims.size; i += 4) {
            const auto d = static_cast<std::int32_t>(u32(dims.data + std::size_t(i)));
            if (d < 0)
                fail("an array with a negative dimension");
            // Saturates rather than wraps: [2^20, 2^20, 2^24] must not come out as 0.
            count = d != 0 && count > kCountCap / std::uint64_t(d) ? kCountCap + 1
                                                                   : count * std::uint64_t(d);
        }
        const Tag name = tagAt(dims.next, end);
        if (name.type != miINT8)
            fail("an array's name is not miINT8");
        if (cls == mxOPAQUE)
            return; // stored with dimensions: matio reads them and the name, nothing else
        const std::size_t rest = name.next;
        const std::uint64_t left = end - rest;
        if (cls == mxCELL) {
            if (count > left / 8)
                fail(tooMany(count, left));
            std::size_t at = rest;
            for (std::uint64_t i = 0; i < count; ++i)
                at = child(at, end, depth);
        } else if (cls == mxSTRUCT) {
            // libmatio reads the field-name length as two raw words, the type (low 16 bits)
            // and the length, whether the element is written small or not, and the names'
            // tag right after them: read it the same way, or a file whose length element is
            // written long (a fuzz finding) has matio see fields this walk never checks.
            if (rest + 8 > end)
                fail("a struct without its field-name length");
            if ((u32(rest) & 0xffffu) != miINT32)
                return; // matio reads no fields ("Error getting fieldname size")
            const std::uint32_t length = u32(rest + 4);
            const Tag names = tagAt(rest + 8, end);
            // matio reads whole names only and pads what it read: a table that is not a
            // whole number of names would leave matio and this walk at different places.
            if (names.type != miINT8 || (length > 0 && names.size % length != 0))
                fail("a struct's field names are not whole miINT8 names");
            const std::uint64_t fields = length > 0 ? names.size / length : 0;
            const std::uint64_t all =
                fields > 0 && count > kCountCap / fields ? kCountCap + 1 : count * fields;
            if (all > (end - names.next) / 8)
                fail(tooMany(all, end - names.next));
            std::size_t at = names.next;
            for (std::uint64_t i = 0; i < all; ++i)
                at = child(at, end, depth);
        } else if (cls == mxSPARSE) {
            if (nzmax > left)
                fail(tooMany(nzmax, left));
        } else if (rest < end) {
            // Numeric and character arrays: at least one byte of data per element.
            const Tag real = tagAt(rest, end);
            if (count > real.size)
                fail(tooMany(count, real.size));
        } else if (count > 0) {
            fail(tooMany(count, 0));
        }
    }

    /// Refuses a variable stored uncompressed that is a function handle: libmatio 1.5 reads
    /// such a handle's parts as variables of their own, frees them with free() and not
    /// Mat_VarFree (leaks found by fuzz_mat), and reads data through them that this walk
    /// does not weigh. MATLAB's default (-v7) compresses every variable; matio does not
    /// look inside a compressed handle.
    void refuseUncompressedHandle(std::size_t begin) const {
        if ((u32(begin + 8) & 0xffu) == mxFUNCTION)
            fail("a MATLAB function handle saved uncompressed (-v6), which libmatio cannot "
                 "read safely; save the file with -v7, or without the handle");
    }

    /// One element inside a cell or struct: an miMATRIX; returns where the next one starts.
    std::size_t child(std::size_t at, std::size_t end, int depth) const {
        const Tag t = tagAt(at, end);
        if (t.type != miMATRIX)
            fail("an element of a cell or struct array is not an array");
        matrix(t.data, std::size_t(t.data + t.size), depth + 1);
        return t.next;
    }

    [[noreturn]] void fail(const std::string& why) const {
        throw InputError(place_ + why + ": the file is damaged");
    }

private:
    static constexpr int kMaxDepth = 32;
    /// Element counts are weighed up to this; any larger one cannot fit a file this reads.
    static constexpr std::uint64_t kCountCap = std::uint64_t(1) << 40;

    static std::string tooMany(std::uint64_t count, std::uint64_t bytes) {
        return "an array declares " + std::to_string(count) + " elements in " +
               std::to_string(bytes) + " bytes";
    }

    std::uint32_t u32(std::size_t at) const {
        std::uint32_t v = 0;
        std::memcpy(&v, bytes_.data() + at, 4);
        return swap_ ? __builtin_bswap32(v) : v;
    }

    std::string_view bytes_;
    bool swap_;
    std::string place_;
};

/// The inflated bytes of a compressed variable, at most `limit` of them.
std::string inflated(std::string_view compressed, std::size_t limit, const std::string& place) {
    z_stream z{};
    if (inflateInit(&z) != Z_OK)
        throw InputError(place + "zlib could not start");
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(compressed.data()));
    z.avail_in = static_cast<uInt>(compressed.size());
    std::string out;
    char buffer[1 << 16];
    int status = Z_OK;
    while (status == Z_OK) {
        z.next_out = reinterpret_cast<Bytef*>(buffer);
        z.avail_out = sizeof buffer;
        status = inflate(&z, Z_NO_FLUSH);
        out.append(buffer, sizeof buffer - z.avail_out);
        if (out.size() > limit) {
            inflateEnd(&z);
            throw InputError(place + "a compressed variable inflates to more than " +
                             std::to_string(limit >> 20) + " MiB");
        }
        if (status == Z_BUF_ERROR && z.avail_in == 0)
            break; // a cut stream: what was inflated is checked, matio reports the rest
    }
    inflateEnd(&z);
    return out;
}

} // namespace

void checkMatStructure(const std::filesystem::path& file, std::size_t inflateLimit) {
    const std::string place = printable(file.generic_string()) + ": ";
    std::ifstream in(file, std::ios::binary);
    const std::string bytes{std::istreambuf_iterator<char>(in), {}};
    // Every MAT-file this reader takes (v5, v7, and v7.3 with its HDF5 body) starts with the
    // 128-byte level-5 header ending in "IM" or "MI". Anything else is refused here: libmatio
    // would try it as a v4 file, whose header sizes it trusts (a 3.6 KB fuzz input had it
    // touch 1.9 GB).
    if (bytes.size() < 128 || (std::string_view(bytes.data() + 126, 2) != "IM" &&
                               std::string_view(bytes.data() + 126, 2) != "MI"))
        throw InputError(place + "not a MATLAB v5/v7 .mat file (no level-5 header; "
                                 "v4 files are not read)");
    const bool swap = std::string_view(bytes.data() + 126, 2) == "MI";
    std::uint16_t version = 0;
    std::memcpy(&version, bytes.data() + 124, 2);
    if (swap)
        version = std::uint16_t((version >> 8) | (version << 8));
    if (version == 0x0200)
        return; // v7.3: the body is HDF5, which matio reads through libhdf5
    Walker top(bytes, swap, place);
    for (std::size_t at = 128; at + 8 <= bytes.size();) {
        const Tag t = top.tagAt(at, bytes.size());
        if (t.type == miCOMPRESSED) {
            const std::string inner = inflated(std::string_view(bytes).substr(t.data, t.size),
                                               inflateLimit, place);
            Walker walker(inner, swap, place);
            if (inner.size() >= 8) {
                const Tag m = walker.tagAt(0, inner.size());
                if (m.type == miMATRIX)
                    walker.matrix(m.data, std::size_t(m.data + m.size), 0);
            }
        } else if (t.type == miMATRIX) {
            top.matrix(t.data, std::size_t(t.data + t.size), 0);
            top.refuseUncompressedHandle(t.data);
        }
        at = t.next;
    }
}

} // namespace koopman::detail
