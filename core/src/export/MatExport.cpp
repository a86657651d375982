/// MATLAB v5 export through libmatio: one struct `sysid` (ModelExport.h, docs/export.md).
#include "koopman/export/ModelExport.h"

#include "Utf.h"

#include "koopman/Error.h"
#include "koopman/data/SafeInput.h"

#include <matio.h>

#include <cmath>
#include <memory>
#include <random>
#include <system_error>

namespace fs = std::filesystem;

namespace koopman {

namespace {

struct VarDeleter {
    void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using Var = std::unique_ptr<matvar_t, VarDeleter>;

Var checked(matvar_t* v, const std::string& what) {
    if (!v)
        throw InputError("libmatio could not create " + what);
    return Var(v);
}

Var charRow(const std::string& text, const std::string& what) {
    std::vector<std::uint16_t> units = detail::utf16(text);
    size_t dims[2] = {units.empty() ? 0u : 1u, units.size()};
    return checked(Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT16, 2, dims, units.data(), 0),
                   what);
}

/// MATLAB's dimensions of a C-order shape, and the element order it stores (column-major).
std::vector<size_t> matDims(const ExportArray& a) {
    switch (a.shape.size()) {
    case 0:
        return {1, 1};
    case 1:
        return {a.shape[0], 1};
    case 2:
        return {a.shape[0], a.shape[1]};
    default: // a stack {pages, rows, cols}: rows x cols x pages, so that X(:,:,k) is one page
        return {a.shape[1], a.shape[2], a.shape[0]};
    }
}

/// Column-major position -> C-order position, for 1-, 2- and 3-dimensional arrays.
std::size_t cOrderIndex(const ExportArray& a, std::size_t columnMajor) {
    if (a.shape.size() < 2)
        return columnMajor;
    const std::size_t rows = a.shape.size() == 2 ? a.shape[0] : a.shape[1];
    const std::size_t cols = a.shape.size() == 2 ? a.shape[1] : a.shape[2];
    const std::size_t page = columnMajor / (rows * cols);
    const std::size_t inPage = columnMajor % (rows * cols);
    const std::size_t r = inPage % rows, c = inPage / rows;
    return page * rows * cols + r * cols + c;
}

Var numeric(const ExportArray& a, const std::string& what) {
    std::vector<size_t> dims = matDims(a);
    const std::size_t n = a.count();
    if (a.kind == ExportArray::Kind::Integer) {
        bool exact = true; // doubles hold every integer up to 2^53
        for (const std::int64_t v : a.integer)
            exact = exact && std::llabs(v) <= (std::int64_t(1) << 53);
        if (!exact) {
            std::vector<std::int64_t> data(n);
            for (std::size_t i = 0; i < n; ++i)
                data[i] = a.integer[cOrderIndex(a, i)];
            return checked(Mat_VarCreate(nullptr, MAT_C_INT64, MAT_T_INT64, int(dims.size()),
                                         dims.data(), data.data(), 0),
                           what);
        }
    }
    std::vector<double> data(n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t k = cOrderIndex(a, i);
        data[i] = a.kind == ExportArray::Kind::Real ? a.real[k] : double(a.integer[k]);
    }
    return checked(Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, int(dims.size()), dims.data(),
                                 data.data(), 0),
                   what);
}

Var variableOf(const ExportArray& a) {
    const std::string what = std::string(kMatStructName) + "." + a.group + "." + a.name;
    if (a.kind == ExportArray::Kind::Text)
        return charRow(a.text.empty() ? std::string() : a.text.front(), what);
    if (a.kind == ExportArray::Kind::TextList) {
        size_t dims[2] = {a.text.size(), 1};
        Var cell =
            checked(Mat_VarCreate(nullptr, MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0), what);
        for (std::size_t i = 0; i < a.text.size(); ++i)
            Mat_VarSetCell(cell.get(), int(i), charRow(a.text[i], what).release());
        return cell;
    }
    return numeric(a, what);
}

/// A 1x1 struct with the given fields, filled by `fill(name) -> Var`.
template <class Fill>
Var structOf(const char* name, const std::vector<std::string>& fields, Fill fill) {
    std::vector<const char*> names;
    for (const std::string& f : fields)
        names.push_back(f.c_str());
    names.push_back(nullptr);
    size_t dims[2] = {1, 1};
    Var s = checked(Mat_VarCreateStruct2(name, 2, dims, names.data()),
                    std::string("struct ") + (name ? name : ""));
    for (const std::string& f : fields)
        Mat_VarSetStructFieldByName(s.get(), f.c_str(), 0, fill(f).release());
    return s;
}

} // namespace

void writeMatFile(const ModelArrays& arrays, const fs::path& file) {
    const std::string place = printable(file.string());
    Var top;
    try {
        top = structOf(kMatStructName, arrays.groups(), [&](const std::string& group) {
            std::vector<std::string> names;
            for (const ExportArray& a : arrays.arrays)
                if (a.group == group)
                    names.push_back(a.name);
            return structOf(nullptr, names, [&](const std::string& name) {
                return variableOf(*arrays.find(group, name));
            });
        });
    } catch (const InputError& e) {
        throw InputError(place + ": " + e.what());
    }
    // A temporary sibling, renamed over the target once complete.
    const fs::path temp = file.parent_path() / ("." + file.filename().string() + ".tmp-" +
                                                std::to_string(std::random_device{}()));
    mat_t* mat = Mat_CreateVer(temp.string().c_str(), nullptr, MAT_FT_MAT5);
    if (!mat)
        throw InputError(place + ": cannot write the .mat file (cannot create " +
                         printable(temp.filename().string()) + " in its folder)");
    const int written = Mat_VarWrite(mat, top.get(), MAT_COMPRESSION_NONE);
    const int closed = Mat_Close(mat);
    std::error_code ec;
    if (written != 0 || closed != 0) {
        fs::remove(temp, ec);
        throw InputError(place + ": libmatio could not write the .mat file (disk full?)");
    }
    fs::rename(temp, file, ec);
    if (ec) {
        std::error_code ignored;
        fs::remove(temp, ignored);
        throw InputError(place + ": cannot write the .mat file: " + ec.message());
    }
}

} // namespace koopman
