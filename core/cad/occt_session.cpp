#include "core/cad/occt_session.h"

#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <StepData_GlobalFactors.hxx>

namespace asbuilt::cad::internal {

std::mutex& StepExchangeMutex() {
  static std::mutex mutex;
  return mutex;
}

void SilenceOcctMessages() {
  static std::once_flag once;
  std::call_once(once, [] {
    Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
  });
}

void ResetStepUnitFactors() {
  StepData_GlobalFactors& factors = StepData_GlobalFactors::Intance();
  factors.SetCascadeUnit(1.0);              // millimetres, OCCT's default
  factors.InitializeFactors(1.0, 1.0, 1.0);  // length, plane angle, solid angle
}

}  // namespace asbuilt::cad::internal
