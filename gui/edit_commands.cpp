#include "gui/edit_commands.h"

#include <QObject>
#include <QUndoStack>

#include "gui/project_document.h"

namespace ffgui {

ToggleSupportCommand::ToggleSupportCommand(ProjectDocument* doc, int vertex, bool was_support)
    : doc_(doc), vertex_(vertex), was_support_(was_support) {
  setText(was_support_ ? QObject::tr("free vertex %1").arg(vertex) : QObject::tr("support vertex %1").arg(vertex));
}

void ToggleSupportCommand::applyAndPush(ProjectDocument* doc, QUndoStack* stack, int vertex) {
  const bool was = doc->supports().at(vertex);
  doc->setSupport(vertex, !was);  // throws when refused
  stack->push(new ToggleSupportCommand(doc, vertex, was));
}

void ToggleSupportCommand::redo() {
  if (first_) {
    first_ = false;  // applied by applyAndPush
    return;
  }
  doc_->setSupport(vertex_, !was_support_);
}
void ToggleSupportCommand::undo() { doc_->setSupport(vertex_, was_support_); }

PlanEditCommand::PlanEditCommand(ProjectDocument* doc, ProjectDocument::PlanSnapshot before, const QString& text)
    : doc_(doc), before_(std::move(before)), after_(doc->snapshot()) {
  setText(text);
}

void PlanEditCommand::redo() {
  if (first_) {
    first_ = false;  // committed by the plan editor
    return;
  }
  doc_->restore(after_);
}
void PlanEditCommand::undo() { doc_->restore(before_); }

PaintLoadsCommand::PaintLoadsCommand(ProjectDocument* doc, std::vector<int> vertices, std::vector<double> before,
                                     std::vector<double> after, bool was_painted)
    : doc_(doc), vertices_(std::move(vertices)), before_(std::move(before)), after_(std::move(after)),
      was_painted_(was_painted) {
  setText(QObject::tr("paint loads (%1 vertices)").arg(vertices_.size()));
}

void PaintLoadsCommand::redo() {
  if (first_) {
    first_ = false;
    return;
  }
  doc_->setLoadsPainted(true);
  doc_->setDistributedLoads(vertices_, after_);
}

void PaintLoadsCommand::undo() {
  doc_->setLoadsPainted(was_painted_);
  doc_->setDistributedLoads(vertices_, before_);
}

SetPointLoadsCommand::SetPointLoadsCommand(ProjectDocument* doc, std::vector<ff::PointLoad> after, const QString& text)
    : doc_(doc), before_(doc->pointLoads()), after_(std::move(after)) {
  setText(text);
}

void SetPointLoadsCommand::redo() { doc_->setPointLoads(after_); }
void SetPointLoadsCommand::undo() { doc_->setPointLoads(before_); }

SetTargetCommand::SetTargetCommand(ProjectDocument* doc, ff::TargetSpec after, const QString& text)
    : doc_(doc), before_(doc->target()), after_(std::move(after)) {
  setText(text);
}

void SetTargetCommand::redo() { doc_->setTarget(after_); }
void SetTargetCommand::undo() { doc_->setTarget(before_); }

SetFitSettingsCommand::SetFitSettingsCommand(ProjectDocument* doc, ff::FitSettings after, const QString& text)
    : doc_(doc), before_(doc->fitSettings()), after_(after) {
  setText(text);
}

void SetFitSettingsCommand::redo() { doc_->setFitSettings(after_); }
void SetFitSettingsCommand::undo() { doc_->setFitSettings(before_); }

SetParameterCommand::SetParameterCommand(ProjectDocument* doc, Kind kind) : doc_(doc), kind_(kind) {}

SetParameterCommand* SetParameterCommand::setH(ProjectDocument* doc, std::optional<double> value) {
  auto* c = new SetParameterCommand(doc, H);
  c->before_ = doc->H();
  c->after_ = value;
  c->setText(value ? QObject::tr("set H = %1").arg(*value) : QObject::tr("set H = auto"));
  return c;
}

SetParameterCommand* SetParameterCommand::setRise(ProjectDocument* doc, std::optional<double> value) {
  auto* c = new SetParameterCommand(doc, Rise);
  c->before_ = doc->rise();
  c->after_ = value;
  c->setText(value ? QObject::tr("set rise = %1").arg(*value) : QObject::tr("no target rise"));
  return c;
}

SetParameterCommand* SetParameterCommand::setMethod(ProjectDocument* doc, ff::CompressionMethod method) {
  auto* c = new SetParameterCommand(doc, Method);
  c->method_before_ = doc->method();
  c->method_after_ = method;
  c->setText(QObject::tr("method %1").arg(ff::toString(method)));
  return c;
}

void SetParameterCommand::apply(const std::optional<double>& value, ff::CompressionMethod method) {
  switch (kind_) {
    case H: doc_->setH(value); break;
    case Rise: doc_->setRise(value); break;
    case Method: doc_->setMethod(method); break;
  }
}

void SetParameterCommand::redo() { apply(after_, method_after_); }
void SetParameterCommand::undo() { apply(before_, method_before_); }

bool SetParameterCommand::mergeWith(const QUndoCommand* other) {
  const auto* o = dynamic_cast<const SetParameterCommand*>(other);
  if (!o || o->kind_ != kind_ || kind_ == Method) return false;
  // Merge only numeric steps of the same spin box (value -> value), not switches to/from auto.
  if (!after_ || !o->before_ || !o->after_) return false;
  after_ = o->after_;
  setText(o->text());
  return true;
}

}  // namespace ffgui
