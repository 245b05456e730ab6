# Tests of dds/
