# Tests of bus/
