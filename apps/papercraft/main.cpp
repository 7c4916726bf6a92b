#include <iostream>
int main() { std::cout << "papercraft skeleton\n"; return 0; }
