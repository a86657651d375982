// .mat import: the public soft-robot file (when ../shared is present) and small files written
// here with libmatio, so that reading both layouts (struct array, cell array of structs),
// numeric conversion and the error messages are tested on any clone.
#include "SessionFixtures.h"
#include "TestSupport.h"

#include "koopman/data/SessionIo.h"

#include <QTemporaryDir>
#include <matio.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>

namespace fs = std::filesystem;
using koopman::RunRole;
using koopman::Session;

namespace {

/// One trial as written to the file: column-major data of t (1 x K), u (K x m), y (K x n).
struct Trial {
    std::vector<double> t;
    std::vector<std::int16_t> u; ///< written as int16 to test the conversion
    std::vector<float> y;        ///< written as single
    std::size_t m = 1, n = 2;
    bool withY = true;
    std::size_t uRows = 0; ///< 0: K (a wrong value makes a wrong shape)
};

Trial trial(std::size_t samples, double offset) {
    Trial tr;
    for (std::size_t k = 0; k < samples; ++k) {
        tr.t.push_back(0.1 * static_cast<double>(k));
        tr.u.push_back(static_cast<std::int16_t>(k + static_cast<std::size_t>(offset)));
    }
    for (std::size_t c = 0; c < 2; ++c)
        for (std::size_t k = 0; k < samples; ++k)
            tr.y.push_back(static_cast<float>(offset + 0.5 * static_cast<double>(k) + 10.0 * c));
    return tr;
}

matvar_t* trialFields(matvar_t* structVar, std::size_t index, Trial& tr) {
    std::size_t tDims[2] = {1, tr.t.size()};
    Mat_VarSetStructFieldByName(
        structVar, "t", index,
        Mat_VarCreate("t", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, tDims, tr.t.data(), 0));
    const std::size_t rows = tr.uRows ? tr.uRows : tr.t.size();
    std::size_t uDims[2] = {rows, tr.u.size() / rows};
    Mat_VarSetStructFieldByName(
        structVar, "u", index,
        Mat_VarCreate("u", MAT_C_INT16, MAT_T_INT16, 2, uDims, tr.u.data(), 0));
    if (tr.withY) {
        std::size_t yDims[2] = {tr.t.size(), tr.n};
        Mat_VarSetStructFieldByName(
            structVar, "y", index,
            Mat_VarCreate("y", MAT_C_SINGLE, MAT_T_SINGLE, 2, yDims, tr.y.data(), 0));
    }
    return structVar;
}

const char* const kFields[] = {"t", "u", "y", nullptr}; // NULL-terminated for matio

/// `name` as a 1 x N struct array.
void writeStructArray(mat_t* mat, const char* name, std::vector<Trial> trials) {
    std::size_t dims[2] = {1, trials.size()};
    matvar_t* var = Mat_VarCreateStruct2(name, 2, dims, kFields);
    for (std::size_t i = 0; i < trials.size(); ++i)
        trialFields(var, i, trials[i]);
    Mat_VarWrite(mat, var, MAT_COMPRESSION_NONE);
    Mat_VarFree(var);
}

/// `name` as a 1 x N cell array of 1 x 1 structs (the layout of Bruder et al.'s file).
void writeCellArray(mat_t* mat, const char* name, std::vector<Trial> trials) {
    std::size_t dims[2] = {1, trials.size()};
    matvar_t* cell = Mat_VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0);
    for (std::size_t i = 0; i < trials.size(); ++i) {
        std::size_t one[2] = {1, 1};
        matvar_t* s = Mat_VarCreateStruct2(nullptr, 2, one, kFields);
        Mat_VarSetCell(cell, static_cast<int>(i), trialFields(s, 0, trials[i]));
    }
    Mat_VarWrite(mat, cell, MAT_COMPRESSION_NONE);
    Mat_VarFree(cell);
}

fs::path matFile(const QTemporaryDir& dir, const char* name,
                 const std::function<void(mat_t*)>& write) {
    const fs::path file = fs::path(dir.path().toStdString()) / name;
    mat_t* mat = Mat_CreateVer(file.string().c_str(), nullptr, MAT_FT_MAT5);
    write(mat);
    Mat_Close(mat);
    return file;
}

std::string readBytes(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

/// The little-endian 32-bit word at `at` (the files these tests write are little-endian).
std::uint32_t bytesAsWord(const std::string& bytes, std::size_t at) {
    std::uint32_t v = 0;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
}

} // namespace

class MatImportTest : public QObject {
    Q_OBJECT
private slots:
    void softRobotFileOpensAsThreeInputsTwoOutputs() {
        if (kwtest::sharedDir().empty())
            QSKIP("../shared is absent (a fresh clone): the public soft-robot file is not here");
        const fs::path file = kwtest::sharedDir() / "data" / "softrobot_train-13_val-4.mat";
        const Session s = koopman::loadSession(file);
        QCOMPARE(s.inputCount(), 3);
        QCOMPARE(s.outputCount(), 2);
        QCOMPARE(s.inputs[0].name, std::string("u1"));
        QCOMPARE(s.inputs[2].name, std::string("u3"));
        QCOMPARE(s.outputs[1].name, std::string("y2"));
        QCOMPARE(s.outputs[1].unit, std::string(""));
        int train = 0, test = 0;
        for (const auto& r : s.runs)
            (r.role == RunRole::Train ? train : test) += 1;
        QCOMPARE(train, 13);
        QCOMPARE(test, 4);
        QCOMPARE(s.runs[0].name, std::string("train-01"));
        QCOMPARE(s.runs[13].name, std::string("test-01"));
        QCOMPARE(s.runs[0].samples(), Eigen::Index(3470));
        QCOMPARE(s.runs[13].samples(), Eigen::Index(123));
        // First samples of train{1} and val{1}, as stored in the file.
        QCOMPARE(s.runs[0].t(0), 0.0);
        KW_EXPECT_NEAR(s.runs[0].u(0, 0), 4.1160230835278826, 1e-15);
        KW_EXPECT_NEAR(s.runs[0].y(0, 0), -1.0480516887170814, 1e-15);
        KW_EXPECT_NEAR(s.runs[0].y(0, 1), -1.1726396284436911, 1e-15);
        KW_EXPECT_NEAR(s.runs[13].u(0, 1), 4.6661446887780986, 1e-15);
        KW_EXPECT_NEAR(s.runs[13].y(0, 0), -5.3937778755521366, 1e-15);
        // Sample period = median step (about 0.083 s); the jitter is reported, not refused.
        KW_EXPECT_NEAR(s.samplePeriod, koopman::medianSamplePeriod(s), 1e-15);
        QVERIFY(s.samplePeriod > 0.08 && s.samplePeriod < 0.086);
        QCOMPARE(s.warnings.size(), std::size_t(1));
        QVERIFY(QString::fromStdString(s.warnings[0]).contains("25%"));
    }

    void structArrayFixtureConvertsNumericClasses() {
        QTemporaryDir dir;
        const fs::path file = matFile(dir, "fixture.mat", [](mat_t* mat) {
            writeStructArray(mat, "train", {trial(5, 0), trial(4, 100)});
            writeStructArray(mat, "test", {trial(3, 200)});
        });
        const Session s = koopman::loadSession(file);
        QCOMPARE(s.inputCount(), 1);
        QCOMPARE(s.outputCount(), 2);
        QCOMPARE(s.runs.size(), std::size_t(3));
        QVERIFY(s.runs[1].role == RunRole::Train);
        QVERIFY(s.runs[2].role == RunRole::Test);
        QCOMPARE(s.runs[1].samples(), Eigen::Index(4));
        QCOMPARE(s.runs[1].u(3, 0), 103.0);              // int16 -> double
        QCOMPARE(s.runs[2].y(2, 1), 200.0 + 1.0 + 10.0); // single -> double, column 2
        QCOMPARE(s.runs[0].t(4), 0.4);
        KW_EXPECT_NEAR(s.samplePeriod, 0.1, 1e-12);
        QVERIFY(s.warnings.empty());
    }

    void importedSessionSavesAndReloadsIdentically() {
        QTemporaryDir dir;
        const fs::path file = matFile(dir, "fixture.mat", [](mat_t* mat) {
            writeStructArray(mat, "train", {trial(5, 0), trial(4, 100)});
            writeStructArray(mat, "val", {trial(3, 200)});
        });
        const Session s = koopman::loadSession(file);
        const fs::path folder = fs::path(dir.path().toStdString()) / "saved";
        koopman::saveSession(s, folder);
        const Session back = koopman::loadSession(folder);
        QCOMPARE(back.runs.size(), s.runs.size());
        QCOMPARE(back.runs[2].file, std::string("runs/test-01.csv"));
        QCOMPARE(back.samplePeriod, s.samplePeriod);
        QVERIFY(back.inputs == s.inputs);
        for (std::size_t i = 0; i < s.runs.size(); ++i) {
            QCOMPARE(back.runs[i].name, s.runs[i].name);
            QVERIFY(back.runs[i].role == s.runs[i].role);
            QVERIFY(back.runs[i].t == s.runs[i].t);
            QVERIFY(back.runs[i].u == s.runs[i].u);
            QVERIFY(back.runs[i].y == s.runs[i].y);
        }
    }

    void cellArrayFixtureWithVal() {
        QTemporaryDir dir;
        const fs::path file = matFile(dir, "cells.mat", [](mat_t* mat) {
            writeCellArray(mat, "train", {trial(6, 0)});
            writeCellArray(mat, "val", {trial(3, 1), trial(4, 2)});
        });
        const Session s = koopman::loadSession(file);
        QCOMPARE(s.runs.size(), std::size_t(3));
        QCOMPARE(s.runs[2].name, std::string("test-02"));
        QCOMPARE(s.runs[2].y(0, 0), 2.0);
    }

    void errorsNameFileVariableElementAndField_data() {
        QTest::addColumn<int>("which");
        QTest::addColumn<QStringList>("expected");
        QTest::newRow("no val/test") << 0 << QStringList{"broken.mat", "'val'", "'test'"};
        QTest::newRow("empty field")
            << 1 << QStringList{"broken.mat", "'test'", "element 2", "field 'y'", "empty"};
        QTest::newRow("missing field")
            << 5 << QStringList{"broken.mat", "'train'", "element 1", "no field 'y'"};
        QTest::newRow("not a struct")
            << 6
            << QStringList{"broken.mat", "variable 'train'", "cell array of structs", "double"};
        QTest::newRow("wrong shape")
            << 2 << QStringList{"broken.mat", "'train'", "element 1", "field 'u'", "shape"};
        QTest::newRow("channel count") << 3 << QStringList{"'train'", "element 2", "columns"};
        QTest::newRow("non-increasing t")
            << 4 << QStringList{"'train'", "element 1", "field 't'", "sample 2", "increase"};
    }
    void errorsNameFileVariableElementAndField() {
        QFETCH(int, which);
        QFETCH(QStringList, expected);
        QTemporaryDir dir;
        const fs::path file = matFile(dir, "broken.mat", [which](mat_t* mat) {
            Trial noY = trial(3, 0);
            noY.withY = false;
            Trial badShape = trial(4, 0);
            badShape.uRows = 2; // 2 x 2 instead of 4 x 1
            Trial twoInputs = trial(4, 0);
            twoInputs.u.insert(twoInputs.u.end(), twoInputs.u.begin(), twoInputs.u.end());
            Trial backwards = trial(4, 0);
            backwards.t[2] = backwards.t[1];
            switch (which) {
            case 0:
                writeStructArray(mat, "train", {trial(3, 0)});
                break;
            case 1:
                writeStructArray(mat, "train", {trial(3, 0)});
                writeCellArray(mat, "test", {trial(3, 0), noY});
                break;
            case 2:
                writeStructArray(mat, "train", {badShape});
                writeStructArray(mat, "test", {trial(3, 0)});
                break;
            case 3:
                writeCellArray(mat, "train", {trial(4, 0), twoInputs});
                writeStructArray(mat, "test", {trial(3, 0)});
                break;
            case 4:
                writeStructArray(mat, "train", {backwards});
                writeStructArray(mat, "test", {trial(3, 0)});
                break;
            case 6: {
                double values[4] = {1, 2, 3, 4};
                std::size_t dims[2] = {2, 2};
                matvar_t* var =
                    Mat_VarCreate("train", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, values, 0);
                Mat_VarWrite(mat, var, MAT_COMPRESSION_NONE);
                Mat_VarFree(var);
                writeStructArray(mat, "test", {trial(3, 0)});
                break;
            }
            case 5: {
                const char* const tuOnly[] = {"t", "u", nullptr};
                std::size_t one[2] = {1, 1};
                matvar_t* var = Mat_VarCreateStruct2("train", 2, one, tuOnly);
                Trial tr = trial(3, 0);
                tr.withY = false;
                trialFields(var, 0, tr);
                Mat_VarWrite(mat, var, MAT_COMPRESSION_NONE);
                Mat_VarFree(var);
                writeStructArray(mat, "test", {trial(3, 0)});
                break;
            }
            }
        });
        const QString m = kwtest::inputErrorOf([&] { (void)koopman::loadSession(file); });
        QVERIFY2(!m.isEmpty(), "expected an InputError");
        qDebug("%s", qPrintable(m));
        for (const QString& part : expected)
            QVERIFY2(m.contains(part), qPrintable(m + "  [missing: " + part + "]"));
    }

    void notAMatFileIsAClearError() {
        QTemporaryDir dir;
        const fs::path file = fs::path(dir.path().toStdString()) / "text.mat";
        kwtest::writeText(file, "this is not a MATLAB file\n");
        const QString m = kwtest::inputErrorOf([&] { (void)koopman::loadSession(file); });
        qDebug("%s", qPrintable(m));
        QVERIFY2(m.contains("text.mat"), qPrintable(m));
    }

    void declaredSizesMustFitTheFile() {
        // fuzz_mat's first find: a 1 KB v7 file whose cell declares ~1.9e9 elements. matio
        // allocated 15 GB for it and read past the end for 37 s; it must be refused at once,
        // before matio sees it, naming the file.
        const fs::path file = kwtest::dataDir() / "bad" / "fuzz" / "mat" / "declared-15gb-cell.mat";
        const QString m = kwtest::inputErrorOf([&] { (void)koopman::loadSession(file); });
        QVERIFY2(m.contains("declared-15gb-cell.mat") && m.contains("damaged"), qPrintable(m));
        // The same check passes every well-formed file: v6, v7 (compressed), struct arrays.
        QTemporaryDir dir;
        const fs::path good = matFile(dir, "good.mat", [](mat_t* mat) {
            writeCellArray(mat, "train", {trial(40, 1.0), trial(30, 2.0)});
            writeStructArray(mat, "val", {trial(20, 3.0)});
        });
        QCOMPARE(int(koopman::loadSession(good).runs.size()), 3);
        // The fuzz seeds (Octave's v6 and compressed v7 files): two training runs, one test.
        const fs::path seeds = kwtest::dataDir().parent_path() / "fuzz" / "corpus" / "mat";
        for (const char* seed : {"cells-v6.mat", "cells-v7.mat", "structs.mat"})
            QCOMPARE(int(koopman::loadSession(seeds / seed).runs.size()), 3);
    }

    // What fuzz_mat found, each a file in tests/data/bad/fuzz/mat/: refused with a message
    // naming the file and what is wrong, before libmatio reads what would hurt.
    void aFuzzFindingIsRefusedNamingTheFile_data() {
        QTest::addColumn<QString>("file");
        QTest::addColumn<QStringList>("expected");
        // A struct array declaring 2^31 - 1 elements and no fields weighs nothing in the
        // structure check. The reader named every element before reading one (50 s and
        // gigabytes for 1e8); elements are read one at a time now: the first has no 't'.
        // (Its field-name length was first written long, which the check refuses by itself
        // now: the file was rewritten in the canonical layout to reach the reader.)
        QTest::newRow("struct array of 2e9 without fields")
            << "struct-array-of-2e9-without-fields.mat"
            << QStringList{"element 1 (train(1)): no field 't'"};
        // A cell whose struct claims 253,955 fields, left by libmatio without names or data;
        // its own field lookup crashed on it (SIGSEGV in release builds). Its dimensions' tag
        // is not where matio reads it.
        QTest::newRow("cell struct with unread fields")
            << "cell-struct-with-unread-fields.mat"
            << QStringList{"an array's dimensions are not miINT32: the file is damaged"};
        // A struct's flags tag claims 11 bytes. Following the tags, the check saw no field
        // names; matio reads the flags as 8 bytes whatever the tag says, found a 1.4 GB
        // field-name table and touched it (2.2 GB resident under ASan).
        QTest::newRow("struct names behind an 11-byte flags tag")
            << "struct-names-behind-an-11-byte-flags-tag.mat"
            << QStringList{"an array's flags are not 8 bytes of miUINT32: the file is damaged"};
        // A v6 file whose first variable is a function handle of two structs. libmatio 1.5
        // reads the parts as variables, then frees them with free(): a leak on every load.
        QTest::newRow("uncompressed function handle")
            << "uncompressed-function-handle.mat"
            << QStringList{"function handle saved uncompressed (-v6)", "save the file with -v7"};
        // A v6 MATLAB object (class 17) whose name declares 4.2 GB. The check skipped objects;
        // matio reserved the name and touched it (4.1 GB resident, 14.5 s in a release build).
        QTest::newRow("object with a 4 GB name")
            << "object-with-a-4gb-name.mat"
            << QStringList{"a data element claims 4227858437 bytes", "the file is damaged"};
    }
    void aFuzzFindingIsRefusedNamingTheFile() {
        QFETCH(QString, file);
        QFETCH(QStringList, expected);
        const fs::path path = kwtest::dataDir() / "bad" / "fuzz" / "mat" / file.toStdString();
        const QString m = kwtest::inputErrorOf([&] { (void)koopman::loadSession(path); });
        QVERIFY2(m.contains(file), qPrintable(m));
        for (const QString& part : expected)
            QVERIFY2(m.contains(part), qPrintable(m + "  [expected: " + part + "]"));
    }

    void anArrayIsCheckedWhereMatioReadsIt() {
        // An array must have the layout every writer produces (the 11-byte flags tag above):
        // each part of it, broken one at a time in a well-formed file, is refused.
        QTemporaryDir dir;
        const fs::path good = matFile(dir, "layout.mat", [](mat_t* mat) {
            writeCellArray(mat, "train", {trial(10, 1.0)});
            writeStructArray(mat, "val", {trial(10, 2.0)});
        });
        QCOMPARE(int(koopman::loadSession(good).runs.size()), 2);
        const std::string bytes = readBytes(good);
        // train: its tag at 128; the flags' tag at 136, the dimensions' tag at 152.
        const struct {
            std::size_t at;
            std::uint32_t value;
            const char* message;
        } breaks[] = {
            {140, 11, "an array's flags are not 8 bytes of miUINT32"},
            {152, 6, "an array's dimensions are not miINT32"},
            {156, 6, "an array's dimensions are not miINT32"},
            {132, std::uint32_t(bytesAsWord(bytes, 132) + 4), "not a multiple of 8 bytes"},
        };
        {
            // An object of nothing but its flags, the file's last bytes: refused before
            // anything past them is read.
            std::string flagsOnly = bytes.substr(0, 128);
            for (std::uint32_t w : {14u, 16u, 6u, 8u, 17u, 0u})
                flagsOnly.append(reinterpret_cast<const char*>(&w), 4);
            const fs::path file = fs::path(dir.path().toStdString()) / "flags-only.mat";
            kwtest::writeText(file, flagsOnly);
            const QString e = kwtest::inputErrorOf([&] { (void)koopman::loadSession(file); });
            QVERIFY2(e.contains("an array without its dimensions"), qPrintable(e));
        }
        for (const auto& b : breaks) {
            std::string broken = bytes;
            std::memcpy(broken.data() + b.at, &b.value, 4);
            const fs::path file = fs::path(dir.path().toStdString()) / "broken.mat";
            kwtest::writeText(file, broken);
            const QString e = kwtest::inputErrorOf([&] { (void)koopman::loadSession(file); });
            QVERIFY2(e.contains(b.message), qPrintable(e + "  [expected: " + b.message + "]"));
        }
    }

    void withoutALevelFiveHeaderIsRefusedBeforeMatio() {
        // fuzz_mat in CI: a 3.6 KB file whose header text was lost. libmatio tried it as a v4
        // file and touched 1.9 GB for 1.7 s; it is refused at once now.
        const fs::path file =
            kwtest::dataDir() / "bad" / "fuzz" / "mat" / "no-level5-header-v4-guess.mat";
        const QString m = kwtest::inputErrorOf([&] { (void)koopman::loadSession(file); });
        QVERIFY2(m.contains("no-level5-header-v4-guess.mat") && m.contains("no level-5 header"),
                 qPrintable(m));
        // A v7.3 file (HDF5 body behind the same header) is not walked as level 5: it loads.
        QTemporaryDir dir;
        const fs::path v73 = fs::path(dir.path().toStdString()) / "v73.mat";
        mat_t* mat = Mat_CreateVer(v73.string().c_str(), nullptr, MAT_FT_MAT73);
        if (!mat)
            QSKIP("this libmatio was built without HDF5 (no v7.3)");
        writeCellArray(mat, "train", {trial(40, 1.0), trial(30, 2.0)});
        writeCellArray(mat, "val", {trial(20, 3.0)});
        Mat_Close(mat);
        QCOMPARE(int(koopman::loadSession(v73).runs.size()), 3);
    }
};

QTEST_GUILESS_MAIN(MatImportTest)
#include "MatImportTest.moc"
