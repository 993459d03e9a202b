// Local modifications of Appendix A (filled in below).
#include <gtest/gtest.h>
