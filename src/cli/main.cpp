// placeholder, replaced by the command table
int main() { return 0; }
