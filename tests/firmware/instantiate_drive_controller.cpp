// Instantiates the control step and the drive's CAN node with the host HAL under the
// firmware's own flags (-fno-exceptions -fno-rtti), so that the link check sees their
// undefined symbols: no heap, no exception machinery, no RTTI, no I/O.
#include "firmware/drive_can_node.hpp"
#include "firmware/drive_controller.hpp"
#include "hal/host/host_hal.hpp"

template class slimo::firmware::DriveController<slimo::hal::host::HostHal>;
template class slimo::firmware::DriveCanNode<
    slimo::firmware::DriveController<slimo::hal::host::HostHal>>;
