fedem_add_test_folder(KIND verification MODULE fe)
