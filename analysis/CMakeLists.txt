# Frequency-domain tools (hpp_frob_design, later hpp_analyze).
