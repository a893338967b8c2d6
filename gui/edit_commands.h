#pragma once
// Every edit a designer makes is one of these QUndoCommands, pushed on the main window's
// QUndoStack: toggling a support, a brush stroke on the load map, adding/removing a point load,
// changing H, the target rise or the method, the sag and "corners only", the fit target. Each
// stores what it needs to restore the previous state exactly (a brush stroke stores the old and
// new loads of the vertices it touched only; a plan edit the plan and supports before and after).
// Edits the document can refuse (free edges: project_document.h) are applied before they are
// pushed (plan_editor.h, ToggleSupportCommand::applyAndPush), so a refused edit leaves no step.
#include <QUndoCommand>

#include <optional>
#include <vector>

#include "formfinding/shell/load_map.h"
#include "formfinding/shell/shell_problem.h"
#include "gui/project_document.h"

class QUndoStack;

namespace ffgui {

class ToggleSupportCommand : public QUndoCommand {
 public:
  // Toggles the vertex's support and pushes the step; throws ff::Error (nothing pushed, the
  // document unchanged) when the document refuses it.
  static void applyAndPush(ProjectDocument* doc, QUndoStack* stack, int vertex);
  void redo() override;
  void undo() override;

 private:
  ToggleSupportCommand(ProjectDocument* doc, int vertex, bool was_support);
  ProjectDocument* doc_;
  int vertex_;
  bool was_support_;
  bool first_ = true;
};

// A plan edit (sag, corners only, a support that re-arches): the document before and after (the
// document holds `after` when the command is made, so the first redo() does nothing).
class PlanEditCommand : public QUndoCommand {
 public:
  PlanEditCommand(ProjectDocument* doc, ProjectDocument::PlanSnapshot before, const QString& text);
  void redo() override;
  void undo() override;

 private:
  ProjectDocument* doc_;
  ProjectDocument::PlanSnapshot before_, after_;
  bool first_ = true;
};

// A brush stroke: the document already holds the new values when the command is pushed (the
// stroke was applied live while painting), so the first redo() does nothing.
class PaintLoadsCommand : public QUndoCommand {
 public:
  PaintLoadsCommand(ProjectDocument* doc, std::vector<int> vertices, std::vector<double> before,
                    std::vector<double> after, bool was_painted);
  void redo() override;
  void undo() override;

 private:
  ProjectDocument* doc_;
  std::vector<int> vertices_;
  std::vector<double> before_, after_;
  bool was_painted_;
  bool first_ = true;
};

class SetPointLoadsCommand : public QUndoCommand {
 public:
  SetPointLoadsCommand(ProjectDocument* doc, std::vector<ff::PointLoad> after, const QString& text);
  void redo() override;
  void undo() override;

 private:
  ProjectDocument* doc_;
  std::vector<ff::PointLoad> before_, after_;
};

// The fit target (ProjectDocument::setTarget): the section before and after.
class SetTargetCommand : public QUndoCommand {
 public:
  SetTargetCommand(ProjectDocument* doc, ff::TargetSpec after, const QString& text);
  void redo() override;
  void undo() override;

 private:
  ProjectDocument* doc_;
  ff::TargetSpec before_, after_;
};

// The fit's options (ProjectDocument::setFitSettings): before and after.
class SetFitSettingsCommand : public QUndoCommand {
 public:
  SetFitSettingsCommand(ProjectDocument* doc, ff::FitSettings after, const QString& text);
  void redo() override;
  void undo() override;

 private:
  ProjectDocument* doc_;
  ff::FitSettings before_, after_;
};

// H, rise and method. Consecutive changes of the same parameter merge into one undo step (a
// spin box being stepped is one edit).
class SetParameterCommand : public QUndoCommand {
 public:
  enum Kind { H = 1, Rise = 2, Method = 3 };
  static SetParameterCommand* setH(ProjectDocument* doc, std::optional<double> value);
  static SetParameterCommand* setRise(ProjectDocument* doc, std::optional<double> value);
  static SetParameterCommand* setMethod(ProjectDocument* doc, ff::CompressionMethod method);
  void redo() override;
  void undo() override;
  int id() const override { return 1000 + kind_; }
  bool mergeWith(const QUndoCommand* other) override;

 private:
  SetParameterCommand(ProjectDocument* doc, Kind kind);
  void apply(const std::optional<double>& value, ff::CompressionMethod method);
  ProjectDocument* doc_;
  Kind kind_;
  std::optional<double> before_, after_;
  ff::CompressionMethod method_before_ = ff::CompressionMethod::Newton, method_after_ = ff::CompressionMethod::Newton;
};

}  // namespace ffgui
