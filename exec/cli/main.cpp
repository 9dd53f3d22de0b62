#include <cstdio>
int main() { std::puts("gr1x: not yet"); return 2; }
