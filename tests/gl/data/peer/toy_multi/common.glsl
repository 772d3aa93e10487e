// Common tab: shared by every tab.
float stepSize() { return 1.0; }
