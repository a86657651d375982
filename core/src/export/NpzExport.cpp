/// NumPy .npz export: one .npy (format 1.0) per array in a zip written with libzip
/// (ModelExport.h, docs/export.md). No Python is needed to write it.
#include "koopman/export/ModelExport.h"

#include "Utf.h"

#include "koopman/Error.h"
#include "koopman/data/SafeInput.h"

#include <zip.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <system_error>

namespace fs = std::filesystem;

namespace koopman {

namespace {

static_assert(sizeof(double) == 8 && sizeof(char32_t) == 4, "the .npy dtypes need these sizes");

/// `bytes` little-endian bytes of `value`, whatever the host's order.
void appendLittle(std::string& out, std::uint64_t value, int bytes) {
    for (int i = 0; i < bytes; ++i)
        out += char((value >> (8 * i)) & 0xFF);
}

/// A Python tuple as numpy writes it: (), (3,), (3, 4), (2, 3, 4).
std::string shapeText(const std::vector<std::size_t>& shape) {
    std::string s = "(";
    for (std::size_t i = 0; i < shape.size(); ++i)
        s += (i > 0 ? ", " : "") + std::to_string(shape[i]);
    return s + (shape.size() == 1 ? ",)" : ")");
}

} // namespace

std::string npzKey(const ExportArray& array) {
    return array.group + "_" + array.name;
}

std::string npyBytes(const ExportArray& a) {
    std::string descr;
    std::string data;
    switch (a.kind) {
    case ExportArray::Kind::Real:
        descr = "<f8";
        for (const double v : a.real) {
            std::uint64_t bits = 0;
            std::memcpy(&bits, &v, 8);
            appendLittle(data, bits, 8);
        }
        break;
    case ExportArray::Kind::Integer:
        descr = "<i8";
        for (const std::int64_t v : a.integer)
            appendLittle(data, std::uint64_t(v), 8);
        break;
    case ExportArray::Kind::Text:
    case ExportArray::Kind::TextList: {
        // Fixed-width UTF-32: every element as wide as the longest (at least one character).
        std::vector<std::vector<char32_t>> items;
        std::size_t width = 1;
        for (const std::string& t : a.text) {
            items.push_back(detail::codePoints(t));
            width = std::max(width, items.back().size());
        }
        if (items.empty() && a.kind == ExportArray::Kind::Text)
            items.emplace_back();
        descr = "<U" + std::to_string(width);
        for (const auto& item : items)
            for (std::size_t i = 0; i < width; ++i)
                appendLittle(data, i < item.size() ? std::uint32_t(item[i]) : 0u, 4);
        break;
    }
    }
    // NEP 1 / numpy.lib.format 1.0: magic, version, header length, a Python dict literal
    // padded with spaces to a multiple of 64 bytes (header included) and ended by '\n'.
    std::string header =
        "{'descr': '" + descr + "', 'fortran_order': False, 'shape': " + shapeText(a.shape) + ", }";
    const std::size_t preamble = 10;
    std::size_t total = preamble + header.size() + 1;
    header.append((64 - total % 64) % 64, ' ');
    header += '\n';
    std::string out = "\x93NUMPY";
    out += char(1);
    out += char(0);
    appendLittle(out, header.size(), 2);
    return out + header + data;
}

void writeNpzFile(const ModelArrays& arrays, const fs::path& file) {
    const std::string place = printable(file.string());
    const fs::path temp = file.parent_path() / ("." + file.filename().string() + ".tmp-" +
                                                std::to_string(std::random_device{}()));
    int error = 0;
    zip_t* zip = zip_open(temp.string().c_str(), ZIP_CREATE | ZIP_EXCL, &error);
    if (!zip) {
        zip_error_t e;
        zip_error_init_with_code(&e, error);
        const std::string why = zip_error_strerror(&e);
        zip_error_fini(&e);
        throw InputError(place + ": cannot write the .npz file (" + why + ")");
    }
    // libzip reads the buffers when it closes the archive: they live until then.
    std::vector<std::string> members;
    members.reserve(arrays.arrays.size());
    const auto fail = [&](const std::string& why) {
        zip_discard(zip);
        std::error_code ignored;
        fs::remove(temp, ignored);
        throw InputError(place + ": cannot write the .npz file (" + why + ")");
    };
    for (const ExportArray& a : arrays.arrays) {
        members.push_back(npyBytes(a));
        zip_source_t* source =
            zip_source_buffer(zip, members.back().data(), members.back().size(), 0);
        if (!source)
            fail(zip_strerror(zip));
        const std::string name = npzKey(a) + ".npy";
        const zip_int64_t index = zip_file_add(zip, name.c_str(), source, ZIP_FL_ENC_UTF_8);
        if (index < 0) {
            zip_source_free(source);
            fail(zip_strerror(zip));
        }
        // Stored, as numpy.savez writes; a fixed date so the same model gives the same bytes.
        if (zip_set_file_compression(zip, zip_uint64_t(index), ZIP_CM_STORE, 0) != 0 ||
            zip_file_set_mtime(zip, zip_uint64_t(index), 315532800, 0) != 0)
            fail(zip_strerror(zip));
    }
    if (zip_close(zip) != 0)
        fail(zip_strerror(zip));
    std::error_code ec;
    fs::rename(temp, file, ec);
    if (ec) {
        std::error_code ignored;
        fs::remove(temp, ignored);
        throw InputError(place + ": cannot write the .npz file: " + ec.message());
    }
}

} // namespace koopman
