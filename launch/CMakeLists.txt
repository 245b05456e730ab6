# The launcher (hpp_launch) and scenario files arrive with the end-to-end issue (#5).
