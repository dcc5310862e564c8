// The one GL header of render/ and app/: glad's GL 3.3 core loader, generated at configure time.
#pragma once

#include <glad/gl.h>
