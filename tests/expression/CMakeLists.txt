# SecondOrderScalar against Eigen's AutoDiff and closed forms (the
# expressions themselves are tested through the parser, tests/io).
hps_add_test(test_expression test_second_order_scalar.cpp)
