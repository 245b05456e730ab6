# IDL types arrive with the DDS runtime issue (#3); generated at build time by fastddsgen.
