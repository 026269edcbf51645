// Links what the firmware image must never contain (the heap and printf), so that a test can
// prove the image check (hal/cortex_m/image_check.cmake) catches them.
#include <cstdio>
#include <cstdlib>

int main() {
  void* p = std::malloc(16);
  std::printf("%p\n", p);
  std::free(p);
  return 0;
}
