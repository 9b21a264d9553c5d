# Hardware-in-the-loop (wire formats, transports, pacer): arrives with the HIL issue. The library
# exists so that the layout and the dependency rule (hil -> msgs only) hold from the start.
add_library(sylva_hil INTERFACE)
add_library(sylva::hil ALIAS sylva_hil)
target_link_libraries(sylva_hil INTERFACE sylva::msgs)
