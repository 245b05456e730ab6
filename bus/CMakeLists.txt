# DDS-free bus layer (interface, in-process bus, link models, lockstep gate): issue #3.
