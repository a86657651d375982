// koopman-cli export end to end (docs/export.md): models of every kind are fitted and saved
// by the built CLI, exported to .mat and .npz, and read back by this test on its own — the
// .mat through libmatio, the .npz by unzipping each member (the `unzip` tool) and parsing the
// .npy header itself — and every matrix, the scaling and the basis description are compared
// BIT FOR BIT with the values in MODEL.json. Bad input is one stderr line naming the file.
#include "CliRunner.h"
#include "TestSupport.h"

#include <QDir>
#include <QFile>
#include <QProcess>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

#include <matio.h>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace {

using nlohmann::json;

QString sessionDir() {
    return QString::fromStdString(
        (kwtest::dataDir() / "conformance" / "pendulum-session").string());
}

json readJson(const QString& path) {
    std::ifstream in(path.toStdString());
    return json::parse(in);
}

std::uint64_t bitsOf(double v) {
    std::uint64_t b = 0;
    std::memcpy(&b, &v, 8);
    return b;
}

/// An array as read back: its shape (C order) and its doubles in C order.
struct ReadArray {
    std::vector<std::size_t> shape;
    std::vector<double> values;
    std::string descr; ///< .npy only
};

/// MODEL.json's {rows, cols, data} (or a list of them: a stack) as the export should hold it.
ReadArray expectedMatrix(const json& m) {
    ReadArray a;
    const json list = m.is_array() ? m : json::array({m});
    for (const json& one : list) {
        a.shape = {one.at("rows").get<std::size_t>(), one.at("cols").get<std::size_t>()};
        for (const json& x : one.at("data"))
            a.values.push_back(x.get<double>());
    }
    if (m.is_array())
        a.shape.insert(a.shape.begin(), list.size());
    return a;
}

bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size())
        return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (bitsOf(a[i]) != bitsOf(b[i]))
            return false;
    return true;
}

// ---- .npz: unzip -p and a .npy parser of our own -------------------------------------------

QByteArray unzipMember(const QString& archive, const QString& member) {
    QProcess p;
    p.start(QStringLiteral("unzip"), {QStringLiteral("-p"), archive, member});
    p.waitForFinished(30000);
    return p.exitCode() == 0 ? p.readAllStandardOutput() : QByteArray();
}

QStringList unzipList(const QString& archive) {
    QProcess p;
    p.start(QStringLiteral("unzip"), {QStringLiteral("-Z1"), archive});
    p.waitForFinished(30000);
    return QString::fromUtf8(p.readAllStandardOutput())
        .split(QLatin1Char('\n'), Qt::SkipEmptyParts);
}

/// Parses a format-1.0 .npy: magic, version, little-endian header length, the dict literal
/// with 'descr', 'fortran_order' and 'shape'; reads '<f8' and '<i8' data (as doubles).
ReadArray parseNpy(const QByteArray& bytes, QString* problem) {
    ReadArray a;
    if (bytes.size() < 10 || !bytes.startsWith("\x93NUMPY") || bytes[6] != 1 || bytes[7] != 0) {
        *problem = QStringLiteral("not a version 1.0 .npy");
        return a;
    }
    const int headerLength = int(std::uint8_t(bytes[8])) | int(std::uint8_t(bytes[9])) << 8;
    const QByteArray header = bytes.mid(10, headerLength);
    if ((10 + headerLength) % 64 != 0 || !header.endsWith('\n'))
        *problem = QStringLiteral("header not padded to 64 bytes with a final newline");
    const QString h = QString::fromLatin1(header);
    const QRegularExpression descr(QStringLiteral("'descr': '([^']*)'"));
    const QRegularExpression fortran(QStringLiteral("'fortran_order': (True|False)"));
    const QRegularExpression shape(QStringLiteral("'shape': \\(([0-9, ]*)\\)"));
    const auto d = descr.match(h), f = fortran.match(h), s = shape.match(h);
    if (!d.hasMatch() || !f.hasMatch() || !s.hasMatch()) {
        *problem = QStringLiteral("header lacks descr, fortran_order or shape: ") + h;
        return a;
    }
    if (f.captured(1) != QLatin1String("False"))
        *problem = QStringLiteral("fortran_order is not False");
    a.descr = d.captured(1).toStdString();
    std::size_t count = 1;
    for (const QString& dim : s.captured(1).split(QLatin1Char(','), Qt::SkipEmptyParts)) {
        a.shape.push_back(dim.trimmed().toULongLong());
        count *= a.shape.back();
    }
    const QByteArray data = bytes.mid(10 + headerLength);
    if (a.descr == "<f8" || a.descr == "<i8") {
        if (std::size_t(data.size()) != count * 8) {
            *problem = QStringLiteral("data size does not match the shape");
            return a;
        }
        for (std::size_t i = 0; i < count; ++i) {
            std::uint64_t bits = 0;
            for (int b = 0; b < 8; ++b)
                bits |= std::uint64_t(std::uint8_t(data[int(i * 8) + b])) << (8 * b);
            if (a.descr == "<f8") {
                double v = 0;
                std::memcpy(&v, &bits, 8);
                a.values.push_back(v);
            } else {
                a.values.push_back(double(std::int64_t(bits)));
            }
        }
    }
    return a;
}

/// The UTF-32 text of a '<U…' .npy scalar.
QString npyText(const QByteArray& bytes) {
    const int headerLength = int(std::uint8_t(bytes[8])) | int(std::uint8_t(bytes[9])) << 8;
    const QByteArray data = bytes.mid(10 + headerLength);
    QString s;
    for (int i = 0; i + 3 < data.size(); i += 4) {
        const char32_t c =
            char32_t(std::uint8_t(data[i])) | char32_t(std::uint8_t(data[i + 1])) << 8 |
            char32_t(std::uint8_t(data[i + 2])) << 16 | char32_t(std::uint8_t(data[i + 3])) << 24;
        if (c == 0)
            break;
        s += QString::fromUcs4(&c, 1);
    }
    return s;
}

// ---- .mat through libmatio -----------------------------------------------------------------

struct MatFile {
    mat_t* mat = nullptr;
    matvar_t* top = nullptr;
    explicit MatFile(const QString& path) {
        mat = Mat_Open(path.toLocal8Bit().constData(), MAT_ACC_RDONLY);
        if (mat)
            top = Mat_VarRead(mat, "sysid");
    }
    ~MatFile() {
        if (top)
            Mat_VarFree(top);
        if (mat)
            Mat_Close(mat);
    }
    matvar_t* field(const char* group, const char* name) const {
        matvar_t* g = top ? Mat_VarGetStructFieldByName(top, group, 0) : nullptr;
        return g ? Mat_VarGetStructFieldByName(g, name, 0) : nullptr;
    }
};

/// A MATLAB double array back in C order: r x c is a matrix, r x c x p a stack of p pages.
ReadArray matArray(const matvar_t* v) {
    ReadArray a;
    if (!v || v->class_type != MAT_C_DOUBLE || v->isComplex)
        return a;
    const std::size_t rows = v->dims[0], cols = v->dims[1];
    const std::size_t pages = v->rank == 3 ? v->dims[2] : 1;
    a.shape = v->rank == 3 ? std::vector<std::size_t>{pages, rows, cols}
                           : std::vector<std::size_t>{rows, cols};
    const auto* data = static_cast<const double*>(v->data);
    for (std::size_t p = 0; p < pages; ++p)
        for (std::size_t r = 0; r < rows; ++r)
            for (std::size_t c = 0; c < cols; ++c)
                a.values.push_back(data[p * rows * cols + c * rows + r]);
    return a;
}

QString matText(const matvar_t* v) {
    if (!v || v->class_type != MAT_C_CHAR)
        return QStringLiteral("<not char>");
    const std::size_t n = v->dims[0] * v->dims[1];
    if (v->data_type == MAT_T_UINT16 || v->data_type == MAT_T_UTF16)
        return QString::fromUtf16(static_cast<const char16_t*>(v->data), qsizetype(n));
    return QString::fromUtf8(static_cast<const char*>(v->data), qsizetype(n));
}

} // namespace

class ExportCliTest : public QObject {
    Q_OBJECT

    QTemporaryDir dir_;
    QString path(const QString& name) const { return dir_.filePath(name); }

    QString fitAndSave(const QString& name, QStringList options) {
        const QString model = path(name + QStringLiteral(".json"));
        QStringList args{QStringLiteral("fit"), sessionDir()};
        args << options << QStringLiteral("--save") << model;
        const kwtest::CliRun r = kwtest::runKoopmanCli(args, 240000);
        if (r.exitCode != 0)
            qWarning().noquote() << "fit failed:" << r.err;
        return r.exitCode == 0 ? model : QString();
    }

    /// Every matrix of the model's JSON with where the export puts it (model_<key>), plus
    /// the scaling and the numeric basis description.
    static std::map<std::string, ReadArray> expectedArrays(const json& saved) {
        std::map<std::string, ReadArray> out;
        for (const auto& [key, v] : saved.at("model").items()) {
            const bool matrix = v.is_object() && v.contains("rows") && v.contains("data");
            const bool stack =
                v.is_array() && !v.empty() && v.front().is_object() && v.front().contains("rows");
            if (matrix || stack)
                out["model." + key] = expectedMatrix(v);
        }
        for (const char* role : {"inputs", "outputs"}) {
            ReadArray center, half;
            for (const json& s : saved.at("scaling").at(role)) {
                center.values.push_back(s.at("center").get<double>());
                half.values.push_back(s.at("half").get<double>());
            }
            center.shape = half.shape = {center.values.size()};
            const std::string prefix = std::string(role).substr(0, std::string(role).size() - 1);
            out["scaling." + prefix + "_center"] = center;
            out["scaling." + prefix + "_half"] = half;
        }
        if (saved.at("model").contains("basis")) {
            const json& basis = saved.at("model").at("basis");
            for (const char* key : {"exponents", "sin", "cos", "centers"}) {
                if (!basis.contains(key) || basis[key].empty())
                    continue;
                ReadArray a;
                a.shape = {basis[key].size(), basis[key].front().size()};
                for (const json& row : basis[key])
                    for (const json& x : row)
                        a.values.push_back(x.get<double>());
                out["basis." + std::string(key)] = a;
            }
            if (basis.contains("sigma")) {
                ReadArray s;
                s.values = {basis["sigma"].get<double>()};
                out["basis.sigma"] = s;
            }
        }
        return out;
    }

    void checkModel(const QString& model, const QStringList& mustHave) {
        QVERIFY2(!model.isEmpty(), "the fit did not save a model");
        const QString mat = model + QStringLiteral(".mat"), npz = model + QStringLiteral(".npz");
        const kwtest::CliRun r =
            kwtest::runKoopmanCli({QStringLiteral("export"), model, QStringLiteral("--mat"), mat,
                                   QStringLiteral("--npz"), npz, QStringLiteral("--json")});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        const json saved = readJson(model);
        const std::map<std::string, ReadArray> expected = expectedArrays(saved);
        for (const QString& key : mustHave)
            QVERIFY2(expected.count(key.toStdString()),
                     qPrintable(QStringLiteral("MODEL.json has no ") + key));

        const MatFile matFile(mat);
        QVERIFY2(matFile.top && matFile.top->class_type == MAT_C_STRUCT,
                 "the .mat holds no struct 'sysid'");
        const QStringList members = unzipList(npz);
        for (const auto& [key, want] : expected) {
            const std::string group = key.substr(0, key.find('.'));
            const std::string name = key.substr(key.find('.') + 1);
            const QString where = model + QStringLiteral(": ") + QString::fromStdString(key);

            // MATLAB: a vector is a column, a scalar 1x1, a stack rows x cols x pages.
            ReadArray fromMat = matArray(matFile.field(group.c_str(), name.c_str()));
            std::vector<std::size_t> matShape = want.shape;
            if (matShape.size() == 1)
                matShape.push_back(1);
            if (matShape.empty())
                matShape = {1, 1};
            QVERIFY2(fromMat.shape == matShape,
                     qPrintable(where + QStringLiteral(" (.mat shape)")));
            QVERIFY2(sameBits(fromMat.values, want.values),
                     qPrintable(where + QStringLiteral(" (.mat values differ)")));

            const QString member = QString::fromStdString(group + "_" + name + ".npy");
            QVERIFY2(members.contains(member), qPrintable(where + QStringLiteral(" (no .npy)")));
            QString problem;
            const ReadArray fromNpz = parseNpy(unzipMember(npz, member), &problem);
            QVERIFY2(problem.isEmpty(), qPrintable(where + QStringLiteral(": ") + problem));
            const bool integers =
                key == "basis.exponents" || key == "basis.sin" || key == "basis.cos";
            QCOMPARE(fromNpz.descr, std::string(integers ? "<i8" : "<f8"));
            QVERIFY2(fromNpz.shape == want.shape,
                     qPrintable(where + QStringLiteral(" (.npy shape)")));
            QVERIFY2(sameBits(fromNpz.values, want.values),
                     qPrintable(where + QStringLiteral(" (.npy values differ)")));
        }
        // The ids and sizes beside the matrices.
        QCOMPARE(matText(matFile.field("plugins", "model")),
                 QString::fromStdString(saved.at("plugins").at("model").get<std::string>()));
        QCOMPARE(npyText(unzipMember(npz, QStringLiteral("plugins_model.npy"))),
                 QString::fromStdString(saved.at("plugins").at("model").get<std::string>()));
        const ReadArray n = matArray(matFile.field("params", "n"));
        QCOMPARE(n.values, std::vector<double>{double(saved.at("outputs").size())});
        const ReadArray m = matArray(matFile.field("params", "m"));
        QCOMPARE(m.values, std::vector<double>{double(saved.at("inputs").size())});
        QString problem;
        const ReadArray nd = parseNpy(unzipMember(npz, QStringLiteral("params_nd.npy")), &problem);
        QCOMPARE(nd.values,
                 std::vector<double>{double(saved.at("config").at("delays").get<int>())});
        QCOMPARE(npyText(unzipMember(npz, QStringLiteral("meta_model_json.npy"))).toStdString(),
                 saved.dump());
        numpyReads(npz, model);
    }

    /// When /usr/bin/python3 has numpy: numpy.load reads every array, and model_A (or W)
    /// equals MODEL.json's exactly (Python's json reads doubles exactly too).
    void numpyReads(const QString& npz, const QString& model) {
        const QString python = QStringLiteral("/usr/bin/python3");
        if (!QFile::exists(python))
            return;
        QProcess probe;
        probe.start(python, {QStringLiteral("-c"), QStringLiteral("import numpy")});
        probe.waitForFinished(30000);
        if (probe.exitCode() != 0)
            return; // numpy is optional: the parser above is the test
        const QString script =
            QStringLiteral("import json, sys, numpy as np\n"
                           "z = np.load(sys.argv[1], allow_pickle=False)\n"
                           "m = json.load(open(sys.argv[2]))['model']\n"
                           "for k in z.files: z[k]\n"
                           "for key in ('A', 'B', 'C', 'W', 'D'):\n"
                           "    if key in m:\n"
                           "        a = z['model_' + key]\n"
                           "        assert a.shape == (m[key]['rows'], m[key]['cols']), key\n"
                           "        assert a.ravel().tolist() == m[key]['data'], key\n"
                           "print('ok', len(z.files))\n");
        QProcess p;
        p.start(python, {QStringLiteral("-c"), script, npz, model});
        p.waitForFinished(60000);
        QVERIFY2(p.exitCode() == 0, qPrintable(QString::fromUtf8(p.readAllStandardError())));
        QVERIFY(p.readAllStandardOutput().startsWith("ok"));
    }

    static void oneLineNaming(const kwtest::CliRun& r, const QString& file) {
        QVERIFY(!r.crashed && !r.timedOut);
        QVERIFY(r.exitCode != 0);
        QCOMPARE(r.errLines().size(), 1);
        QVERIFY2(r.err.contains(file), qPrintable(r.err));
    }

private slots:
    void initTestCase() {
        QVERIFY(dir_.isValid());
        if (QStandardPaths::findExecutable(QStringLiteral("unzip")).isEmpty())
            QSKIP("the unzip tool is not installed (Debian: unzip)");
    }

    void linearMonomialIsExact() {
        checkModel(fitAndSave(QStringLiteral("klm"),
                              {QStringLiteral("--model"), QStringLiteral("linear"),
                               QStringLiteral("--basis"), QStringLiteral("monomial"),
                               QStringLiteral("--degree"), QStringLiteral("2"),
                               QStringLiteral("--delays"), QStringLiteral("2")}),
                   {QStringLiteral("model.A"), QStringLiteral("model.B"), QStringLiteral("model.C"),
                    QStringLiteral("basis.exponents")});
    }

    void bilinearHermiteStacksH() {
        // Two inputs: H is a stack of two N x N blocks.
        checkModel(fitAndSave(QStringLiteral("kbm"),
                              {QStringLiteral("--model"), QStringLiteral("bilinear"),
                               QStringLiteral("--basis"), QStringLiteral("hermite"),
                               QStringLiteral("--degree"), QStringLiteral("2")}),
                   {QStringLiteral("model.A"), QStringLiteral("model.H"),
                    QStringLiteral("basis.exponents")});
    }

    void nonlinearGaussianKeepsCenters() {
        checkModel(fitAndSave(QStringLiteral("knm"),
                              {QStringLiteral("--model"), QStringLiteral("nonlinear"),
                               QStringLiteral("--basis"), QStringLiteral("gaussian"),
                               QStringLiteral("--degree"), QStringLiteral("6"),
                               QStringLiteral("--seed"), QStringLiteral("7")}),
                   {QStringLiteral("model.W"), QStringLiteral("basis.centers"),
                    QStringLiteral("basis.sigma")});
    }

    void fourierKeepsMultipliers() {
        checkModel(
            fitAndSave(QStringLiteral("fourier"),
                       {QStringLiteral("--model"), QStringLiteral("linear"),
                        QStringLiteral("--basis"), QStringLiteral("fourier"),
                        QStringLiteral("--degree"), QStringLiteral("1")}),
            {QStringLiteral("model.A"), QStringLiteral("basis.sin"), QStringLiteral("basis.cos")});
    }

    void stateSpaceKeepsDAndMeans() {
        checkModel(
            fitAndSave(QStringLiteral("ssm"), {QStringLiteral("--model"), QStringLiteral("ssm")}),
            {QStringLiteral("model.A"), QStringLiteral("model.D"),
             QStringLiteral("model.input_mean"), QStringLiteral("model.output_mean")});
    }

    void unwritablePathIsOneLine() {
        const QString model = fitAndSave(QStringLiteral("bad-target"),
                                         {QStringLiteral("--model"), QStringLiteral("ssm")});
        QVERIFY(!model.isEmpty());
        for (const char* option : {"--mat", "--npz"}) {
            const QString target = path(QStringLiteral("no-such-folder/out.x"));
            const kwtest::CliRun r = kwtest::runKoopmanCli(
                {QStringLiteral("export"), model, QString::fromLatin1(option), target});
            oneLineNaming(r, target);
            QVERIFY(!QFile::exists(target));
        }
        const kwtest::CliRun none = kwtest::runKoopmanCli({QStringLiteral("export"), model});
        QVERIFY(none.exitCode != 0);
        QCOMPARE(none.errLines().size(), 1);
    }

    void brokenModelIsOneLineNamingIt() {
        const QString good = fitAndSave(QStringLiteral("broken-source"),
                                        {QStringLiteral("--model"), QStringLiteral("linear"),
                                         QStringLiteral("--basis"), QStringLiteral("monomial"),
                                         QStringLiteral("--degree"), QStringLiteral("2")});
        QVERIFY(!good.isEmpty());
        json saved = readJson(good);
        std::string text = saved.dump();
        const auto write = [&](const QString& name, const std::string& content) {
            QFile f(path(name));
            f.open(QIODevice::WriteOnly);
            f.write(content.data(), qint64(content.size()));
            return path(name);
        };
        json shortA = saved;
        shortA["model"]["A"]["data"].erase(shortA["model"]["A"]["data"].begin());
        json wrongFormat = saved;
        wrongFormat["format"] = "koopman-session";
        const QStringList broken{write(QStringLiteral("cut.json"), text.substr(0, text.size() / 2)),
                                 write(QStringLiteral("short-a.json"), shortA.dump()),
                                 write(QStringLiteral("format.json"), wrongFormat.dump()),
                                 path(QStringLiteral("missing.json"))};
        for (const QString& file : broken) {
            const QString out = path(QStringLiteral("never.npz"));
            const kwtest::CliRun r = kwtest::runKoopmanCli(
                {QStringLiteral("export"), file, QStringLiteral("--npz"), out});
            oneLineNaming(r, file);
            QVERIFY(!QFile::exists(out));
        }
    }
};

QTEST_GUILESS_MAIN(ExportCliTest)
#include "ExportCliTest.moc"
