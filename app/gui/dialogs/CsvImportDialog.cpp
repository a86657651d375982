#include "gui/dialogs/CsvImportDialog.h"

#include "koopman/Error.h"
#include "koopman/data/SafeInput.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QFile>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

namespace kw {

CsvImportDialog::CsvImportDialog(const QString& csvPath, QWidget* parent) : QDialog(parent) {
    setWindowTitle(tr("Import CSV: choose inputs and outputs"));
    // A FIFO would block the GUI and /dev/zero feed readLine forever: regular files only,
    // and the header line read up to 1 MiB (docs/hardening.md).
    try {
        koopman::requireRegularFile(csvPath.toStdString(), koopman::kMaxRunFileBytes,
                                    csvPath.toStdString());
    } catch (const koopman::InputError& e) {
        error_ = QString::fromStdString(e.what());
        return;
    }
    QFile file(csvPath);
    if (!file.open(QIODevice::ReadOnly | QIODevice::Text)) {
        error_ = tr("%1: cannot open (%2)").arg(csvPath, file.errorString());
        return;
    }
    const QString line = QString::fromUtf8(file.readLine(qint64(1) << 20)).trimmed();
    header_ = line.split(QLatin1Char(','));
    for (QString& h : header_)
        h = h.trimmed();
    if (line.isEmpty() || header_.size() < 3) {
        error_ = tr("%1: the header needs a time column and at least one input and one output "
                    "column").arg(csvPath);
        return;
    }
    table_ = new QTableWidget(int(header_.size()) - 1, 2, this);
    table_->setHorizontalHeaderLabels({tr("Column"), tr("Use")});
    table_->horizontalHeader()->setStretchLastSection(true);
    for (int i = 1; i < header_.size(); ++i) {
        table_->setItem(i - 1, 0, new QTableWidgetItem(header_[i]));
        auto* use = new QComboBox(table_);
        use->addItems({QStringLiteral("ignore"), QStringLiteral("input"), QStringLiteral("output")});
        use->setCurrentIndex(i == header_.size() - 1 ? 2 : 1);
        table_->setCellWidget(i - 1, 1, use);
    }
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
    connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    auto* layout = new QVBoxLayout(this);
    layout->addWidget(new QLabel(tr("Time is the first column (%1).").arg(header_.value(0)), this));
    layout->addWidget(table_);
    layout->addWidget(buttons);
}

koopman::CsvColumns CsvImportDialog::columns() const {
    koopman::CsvColumns out;
    if (!table_)
        return out;
    for (int r = 0; r < table_->rowCount(); ++r) {
        const auto* use = qobject_cast<QComboBox*>(table_->cellWidget(r, 1));
        const std::string name = table_->item(r, 0)->text().toStdString();
        if (use->currentIndex() == 1)
            out.inputs.push_back(name);
        else if (use->currentIndex() == 2)
            out.outputs.push_back(name);
    }
    return out;
}

void CsvImportDialog::setUse(const QString& column, const QString& use) {
    if (!table_)
        return;
    for (int r = 0; r < table_->rowCount(); ++r)
        if (table_->item(r, 0)->text() == column)
            qobject_cast<QComboBox*>(table_->cellWidget(r, 1))->setCurrentText(use);
}

} // namespace kw
