// Collects the error and warning messages a VTK algorithm emits (instead of letting VTK print them
// to stderr), so a tool can return them inside its Result with the file's name.
#pragma once

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkNew.h>
#include <vtkObject.h>

#include <string>

namespace trocar::assets {

class VtkErrors {
 public:
  explicit VtkErrors(vtkObject* watched) {
    callback_->SetClientData(this);
    callback_->SetCallback(&VtkErrors::on_event);
    watched->AddObserver(vtkCommand::ErrorEvent, callback_);
    watched->AddObserver(vtkCommand::WarningEvent, callback_);
  }
  bool any() const { return !text_.empty(); }
  const std::string& text() const { return text_; }

 private:
  static void on_event(vtkObject*, unsigned long, void* self, void* call_data) {
    auto* me = static_cast<VtkErrors*>(self);
    std::string msg = call_data != nullptr ? static_cast<const char*>(call_data) : "VTK error";
    while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
    if (me->text_.size() < 2000) me->text_ += (me->text_.empty() ? "" : "; ") + msg;
  }
  vtkNew<vtkCallbackCommand> callback_;
  std::string text_;
};

}  // namespace trocar::assets
