# The one Fast DDS layer (RAII participant, typed readers/writers, DDS bus): issue #3.
