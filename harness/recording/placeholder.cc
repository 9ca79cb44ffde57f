// Placeholder until the recording sources land.
