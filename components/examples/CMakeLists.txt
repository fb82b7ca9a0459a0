# Small components that exercise the host: used by the host tests, the delivery benchmark and
# as templates for new components.
peral_component(TYPE talker SOURCES talker_component.cpp)
peral_component(TYPE listener SOURCES listener_component.cpp)
peral_component(TYPE thrower SOURCES thrower_component.cpp)
