/// MATLAB v5/v7 import through libmatio: `train` and `val`/`test` as cell arrays of structs
/// (Bruder et al.'s soft-robot data) or struct arrays, elements with fields t, u, y.
#include "NumberText.h"
#include "koopman/Error.h"
#include "koopman/data/SafeInput.h"
#include "koopman/data/SessionIo.h"

#include "MatStructureCheck.h"

#include <matio.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>

namespace fs = std::filesystem;

namespace koopman {

namespace {

/// matio reports problems through a global log function (by default to stderr); the last
/// message is kept instead so that it can end up in the InputError.
thread_local std::string lastMatioMessage;

void keepMatioMessage(int, char* message) {
    lastMatioMessage = message ? message : "";
}

void installMatioLog() {
    static std::once_flag once;
    std::call_once(once, [] { Mat_LogInitFunc("koopman-workbench", keepMatioMessage); });
}

struct MatCloser {
    void operator()(mat_t* mat) const { Mat_Close(mat); }
};
struct VarFreer {
    void operator()(matvar_t* var) const { Mat_VarFree(var); }
};

/// One element of `train` / `val`: its struct and how messages name it.
struct Element {
    matvar_t* structVar = nullptr; ///< owned by the top-level variable
    std::size_t index = 0;         ///< 0-based index into the struct (struct arrays)
    std::string place;             ///< "<file>: variable 'train', element 3 (train{3})"
};

std::size_t elementCount(const matvar_t* var) {
    std::size_t n = 1;
    for (int d = 0; d < var->rank; ++d)
        n *= var->dims[d];
    return n;
}

/// MATLAB's own name of a class, for messages.
std::string className(matio_classes c) {
    switch (c) {
    case MAT_C_CELL:
        return "cell";
    case MAT_C_STRUCT:
        return "struct";
    case MAT_C_OBJECT:
        return "object";
    case MAT_C_CHAR:
        return "char";
    case MAT_C_SPARSE:
        return "sparse";
    case MAT_C_DOUBLE:
        return "double";
    case MAT_C_SINGLE:
        return "single";
    case MAT_C_FUNCTION:
        return "function handle";
    case MAT_C_OPAQUE:
        return "opaque";
    default:
        return "class " + std::to_string(static_cast<int>(c));
    }
}

template <typename T>
void convertInto(const void* data, std::size_t count, std::vector<double>& out) {
    const T* p = static_cast<const T*>(data);
    out.resize(count);
    for (std::size_t i = 0; i < count; ++i)
        out[i] = static_cast<double>(p[i]);
}

/// The numeric values of a field, column-major as MATLAB stores them, converted to double.
std::vector<double> numericValues(const matvar_t* field, const std::string& place) {
    if (field->isComplex)
        throw InputError(place + ": complex values are not supported");
    if (field->data == nullptr && elementCount(field) > 0)
        throw InputError(place + ": the data could not be read");
    const std::size_t count = elementCount(field);
    std::vector<double> v;
    switch (field->class_type) {
    case MAT_C_DOUBLE:
        convertInto<double>(field->data, count, v);
        break;
    case MAT_C_SINGLE:
        convertInto<float>(field->data, count, v);
        break;
    case MAT_C_INT8:
        convertInto<std::int8_t>(field->data, count, v);
        break;
    case MAT_C_UINT8:
        convertInto<std::uint8_t>(field->data, count, v);
        break;
    case MAT_C_INT16:
        convertInto<std::int16_t>(field->data, count, v);
        break;
    case MAT_C_UINT16:
        convertInto<std::uint16_t>(field->data, count, v);
        break;
    case MAT_C_INT32:
        convertInto<std::int32_t>(field->data, count, v);
        break;
    case MAT_C_UINT32:
        convertInto<std::uint32_t>(field->data, count, v);
        break;
    case MAT_C_INT64:
        convertInto<std::int64_t>(field->data, count, v);
        break;
    case MAT_C_UINT64:
        convertInto<std::uint64_t>(field->data, count, v);
        break;
    default:
        throw InputError(place + ": not a numeric array (MATLAB " + className(field->class_type) +
                         ")");
    }
    return v;
}

std::string shapeOf(const matvar_t* var) {
    std::string s;
    for (int d = 0; d < var->rank; ++d)
        s += (d ? "x" : "") + std::to_string(var->dims[d]);
    return s;
}

matvar_t* fieldOf(const Element& e, const char* name) {
    matvar_t* field = Mat_VarGetStructFieldByName(e.structVar, name, e.index);
    if (field == nullptr)
        throw InputError(e.place + ": no field '" + name + "' (each element needs t, u and y)");
    // The elements of a MATLAB struct array share their fields: one left unset is empty.
    if (elementCount(field) == 0)
        throw InputError(e.place + ", field '" + name + "': empty (" + shapeOf(field) +
                         "); each element needs t, u and y");
    return field;
}

/// A K x cols matrix field (u or y). A 1 x K row is taken as K x 1 (one channel).
Matrix matrixField(const Element& e, const char* name, Index k) {
    const matvar_t* field = fieldOf(e, name);
    const std::string place = e.place + ", field '" + name + "'";
    if (field->rank != 2)
        throw InputError(place + ": a " + shapeOf(field) + " array, expected K x columns");
    const auto rows = static_cast<Index>(field->dims[0]);
    const auto cols = static_cast<Index>(field->dims[1]);
    const std::vector<double> v = numericValues(field, place);
    if (rows == k && cols >= 1)
        return Eigen::Map<const Matrix>(v.data(), rows, cols);
    if (rows == 1 && cols == k)
        return Eigen::Map<const Matrix>(v.data(), k, 1);
    throw InputError(place + ": shape " + shapeOf(field) + " does not match the " +
                     std::to_string(k) + " samples of 't' (expected " + std::to_string(k) +
                     " x columns)");
}

Vector timeField(const Element& e) {
    const matvar_t* field = fieldOf(e, "t");
    const std::string place = e.place + ", field 't'";
    if (field->rank != 2 || (field->dims[0] != 1 && field->dims[1] != 1) ||
        elementCount(field) == 0)
        throw InputError(place + ": shape " + shapeOf(field) +
                         ", expected a K x 1 or 1 x K vector");
    const std::vector<double> v = numericValues(field, place);
    return Eigen::Map<const Vector>(v.data(), static_cast<Index>(v.size()));
}

void checkFinite(const Element& e, const char* name, const Matrix& m) {
    for (Index c = 0; c < m.cols(); ++c)
        for (Index r = 0; r < m.rows(); ++r)
            if (!std::isfinite(m(r, c)))
                throw InputError(e.place + ", field '" + name + "', sample " + std::to_string(r) +
                                 " (MATLAB row " + std::to_string(r + 1) + "), column " +
                                 std::to_string(c + 1) + ": value " +
                                 detail::formatNumber(m(r, c)) + " is not a finite number");
}

/// libmatio can leave a struct it failed to read half made: a field count with no names and
/// no data (a fuzz finding, 253,955 fields claimed by a cell's struct), which its own field
/// lookup then dereferences. Refused here, before any lookup.
void requireReadableStruct(const matvar_t* s, const std::string& place) {
    const unsigned fields = Mat_VarGetNumberOfFields(const_cast<matvar_t*>(s));
    if (fields == 0)
        return; // no fields: the lookup finds none and says which is missing
    char* const* names = Mat_VarGetStructFieldnames(s);
    bool readable = names != nullptr && (s->data != nullptr || elementCount(s) == 0);
    for (unsigned f = 0; readable && f < fields; ++f)
        readable = names[f] != nullptr;
    if (!readable)
        throw InputError(place + ": its " + std::to_string(fields) +
                         " fields could not be read: the file is damaged");
}

/// Element `i` of `train` / `val`, made when it is read: a struct array may declare millions
/// of elements with no fields at all (nothing for the structure check to weigh), and naming
/// each of them up front took 50 s and gigabytes before the first one was found empty (a fuzz
/// finding). Read one at a time, the first such element fails at once.
Element elementAt(matvar_t* var, std::size_t i, const std::string& varPlace,
                  const std::string& name) {
    Element e;
    if (var->class_type == MAT_C_CELL) {
        e.place = varPlace + ", element " + std::to_string(i + 1) + " (" + name + "{" +
                  std::to_string(i + 1) + "})";
        e.structVar = Mat_VarGetCell(var, static_cast<int>(i));
        if (e.structVar == nullptr || e.structVar->class_type != MAT_C_STRUCT)
            throw InputError(e.place + ": not a struct (each element needs fields t, u, y)");
        if (elementCount(e.structVar) != 1)
            throw InputError(e.place + ": a " + shapeOf(e.structVar) +
                             " struct array, expected one struct");
        requireReadableStruct(e.structVar, e.place);
    } else {
        e.place = varPlace + ", element " + std::to_string(i + 1) + " (" + name + "(" +
                  std::to_string(i + 1) + "))";
        e.structVar = var;
        e.index = i;
        requireReadableStruct(var, e.place);
    }
    return e;
}

std::string runName(const std::string& prefix, std::size_t i, std::size_t count) {
    std::string number = std::to_string(i + 1);
    const std::size_t width = std::to_string(count).size();
    while (number.size() < std::max<std::size_t>(width, 2))
        number.insert(number.begin(), '0');
    return prefix + "-" + number;
}

using VarPtr = std::unique_ptr<matvar_t, VarFreer>;

/// The variables `train`, `val` and `test`, read in one pass over the file: reading each by
/// name makes matio scan the file from the start every time (0.8 s instead of 0.23 s on the
/// public 2 MB soft-robot file). A variable the pass missed (matio stops at one it can not
/// read) is looked up by name as well.
std::map<std::string, VarPtr> readSessionVariables(mat_t* mat) {
    std::map<std::string, VarPtr> found;
    while (matvar_t* raw = Mat_VarReadNext(mat)) {
        VarPtr var(raw);
        const std::string name = var->name ? var->name : "";
        if ((name == "train" || name == "val" || name == "test") && !found.count(name))
            found[name] = std::move(var);
    }
    const auto lookUp = [&](const char* name) {
        if (!found.count(name))
            if (matvar_t* raw = Mat_VarRead(mat, name))
                found[name] = VarPtr(raw);
    };
    lookUp("train");
    if (!found.count("val") && !found.count("test")) {
        lookUp("val");
        lookUp("test");
    }
    return found;
}

void readVariable(matvar_t* var, const char* variable, const std::string& runPrefix, RunRole role,
                  Session& s, const std::string& filePlace) {
    const std::string varPlace = filePlace + "variable '" + variable + "'";
    if (var->class_type != MAT_C_CELL && var->class_type != MAT_C_STRUCT)
        throw InputError(varPlace +
                         ": expected a cell array of structs or a struct array, not a MATLAB " +
                         className(var->class_type));
    const std::size_t count = elementCount(var);
    if (count == 0)
        throw InputError(varPlace + ": holds no elements");
    for (std::size_t i = 0; i < count; ++i) {
        const Element e = elementAt(var, i, varPlace, variable);
        Run run;
        run.name = runName(runPrefix, i, count);
        run.role = role;
        run.t = timeField(e);
        run.u = matrixField(e, "u", run.t.size());
        run.y = matrixField(e, "y", run.t.size());
        checkFinite(e, "t", run.t);
        checkFinite(e, "u", run.u);
        checkFinite(e, "y", run.y);
        if (s.runs.empty()) {
            for (Index c = 0; c < run.u.cols(); ++c)
                s.inputs.push_back({"u" + std::to_string(c + 1), ""});
            for (Index c = 0; c < run.y.cols(); ++c)
                s.outputs.push_back({"y" + std::to_string(c + 1), ""});
        }
        if (run.u.cols() != s.inputCount() || run.y.cols() != s.outputCount())
            throw InputError(e.place + ": " + std::to_string(run.u.cols()) + " input and " +
                             std::to_string(run.y.cols()) +
                             " output columns in 'u' and 'y', but "
                             "the first element has " +
                             std::to_string(s.inputCount()) + " and " +
                             std::to_string(s.outputCount()));
        for (Index k = 1; k < run.t.size(); ++k)
            if (!(run.t(k) > run.t(k - 1)))
                throw InputError(e.place + ", field 't', sample " + std::to_string(k) +
                                 " (MATLAB index " + std::to_string(k + 1) + "): time " +
                                 detail::formatNumber(run.t(k)) + " does not increase (previous " +
                                 detail::formatNumber(run.t(k - 1)) + ")");
        s.runs.push_back(std::move(run));
    }
}

} // namespace

Session loadMatSession(const fs::path& path) {
    installMatioLog();
    const std::string filePlace = printable(path.generic_string()) + ": ";
    std::error_code ec;
    if (!fs::exists(path, ec))
        throw InputError(filePlace + "no such file");
    // libmatio opens the file itself: a FIFO would block it, /dev/zero feed it forever.
    requireRegularFile(path, kMaxRunFileBytes, path.generic_string());
    detail::checkMatStructure(path); // before matio trusts a declared size
    lastMatioMessage.clear();
    std::unique_ptr<mat_t, MatCloser> mat(Mat_Open(path.string().c_str(), MAT_ACC_RDONLY));
    if (!mat)
        throw InputError(filePlace + "not a MATLAB v5/v7 .mat file libmatio can read" +
                         (lastMatioMessage.empty() ? "" : " (" + lastMatioMessage + ")"));
    lastMatioMessage.clear();
    std::map<std::string, VarPtr> vars = readSessionVariables(mat.get());
    const std::string why = lastMatioMessage.empty() ? "" : " (libmatio: " + lastMatioMessage + ")";
    if (!vars.count("train"))
        throw InputError(filePlace + "no variable 'train' (expected 'train' and 'val' or 'test')" +
                         why);
    const char* testName = vars.count("val") ? "val" : vars.count("test") ? "test" : nullptr;
    if (testName == nullptr)
        throw InputError(filePlace + "no variable 'val' or 'test' beside 'train'" + why);

    Session s;
    s.name = path.stem().string();
    s.rig = {{"kind", "mat-import"}, {"description", "imported from " + path.filename().string()}};
    s.source = path;
    readVariable(vars.at("train").get(), "train", "train", RunRole::Train, s, filePlace);
    readVariable(vars.at(testName).get(), testName, "test", RunRole::Test, s, filePlace);
    s.samplePeriod = medianSamplePeriod(s);
    validateSession(s);
    return s;
}

} // namespace koopman
