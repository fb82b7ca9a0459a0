# Example components: templates for new components, used by config/examples/chatter.yaml, the
# host tests and the delivery benchmark. (The host tests' fault injector lives in tests/host.)
peral_component(TYPE talker SOURCES talker_component.cpp)
peral_component(TYPE listener SOURCES listener_component.cpp LIBS peral::util)
